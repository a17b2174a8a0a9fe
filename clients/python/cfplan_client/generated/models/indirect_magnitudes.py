from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="IndirectMagnitudes")



@_attrs_define
class IndirectMagnitudes:
    """ Indirect specification of the norms (eqs 6–11, 45–48); every magnitude is positive.

        Attributes:
            angular_speed (float): `ω̄` (rad/s), eq 48.
            force (float): `f̄` (N), eq 45.
            speed (float): `v̄` (m/s) of the reference point, eq 47.
            torque (float): `τ̄` (N·m) at the reference point, eq 46.
            compliance (float | Unset): `c` of eq 9 (m/N, default 1).
            mass (float | Unset): `m` of eq 6 (kg, default 1).
            reference_point (list[float] | Unset): The reference point `[x, y, z]` on the object (m, object frame; default
                its origin).
     """

    angular_speed: float
    force: float
    speed: float
    torque: float
    compliance: float | Unset = UNSET
    mass: float | Unset = UNSET
    reference_point: list[float] | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        angular_speed = self.angular_speed

        force = self.force

        speed = self.speed

        torque = self.torque

        compliance = self.compliance

        mass = self.mass

        reference_point: list[float] | Unset = UNSET
        if not isinstance(self.reference_point, Unset):
            reference_point = self.reference_point




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "angular_speed": angular_speed,
            "force": force,
            "speed": speed,
            "torque": torque,
        })
        if compliance is not UNSET:
            field_dict["compliance"] = compliance
        if mass is not UNSET:
            field_dict["mass"] = mass
        if reference_point is not UNSET:
            field_dict["reference_point"] = reference_point

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        angular_speed = d.pop("angular_speed")

        force = d.pop("force")

        speed = d.pop("speed")

        torque = d.pop("torque")

        compliance = d.pop("compliance", UNSET)

        mass = d.pop("mass", UNSET)

        reference_point = cast(list[float], d.pop("reference_point", UNSET))


        indirect_magnitudes = cls(
            angular_speed=angular_speed,
            force=force,
            speed=speed,
            torque=torque,
            compliance=compliance,
            mass=mass,
            reference_point=reference_point,
        )

        return indirect_magnitudes


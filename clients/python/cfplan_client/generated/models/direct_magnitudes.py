from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="DirectMagnitudes")



@_attrs_define
class DirectMagnitudes:
    """ Direct specification of the norms (§4.1.1): symmetric positive definite 6×6 matrices.

        Attributes:
            compliance (list[list[float]]): `C` (row-major 6×6; m/N, 1/N, 1/(N·m) blocks).
            inertia (list[list[float]]): `M` (row-major 6×6; kg, kg·m, kg·m² blocks).
            kinetic_energy (float): `E_kin` (J).
            potential_energy (float): `E_pot` (J), per wrench-controlled direction (eq 24).
            reference_point (list[float] | Unset): The reference point `[x, y, z]` on the object (m, object frame; default
                its origin).
     """

    compliance: list[list[float]]
    inertia: list[list[float]]
    kinetic_energy: float
    potential_energy: float
    reference_point: list[float] | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        compliance = []
        for compliance_item_data in self.compliance:
            compliance_item = compliance_item_data


            compliance.append(compliance_item)



        inertia = []
        for inertia_item_data in self.inertia:
            inertia_item = inertia_item_data


            inertia.append(inertia_item)



        kinetic_energy = self.kinetic_energy

        potential_energy = self.potential_energy

        reference_point: list[float] | Unset = UNSET
        if not isinstance(self.reference_point, Unset):
            reference_point = self.reference_point




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "compliance": compliance,
            "inertia": inertia,
            "kinetic_energy": kinetic_energy,
            "potential_energy": potential_energy,
        })
        if reference_point is not UNSET:
            field_dict["reference_point"] = reference_point

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        compliance = []
        _compliance = d.pop("compliance")
        for compliance_item_data in (_compliance):
            compliance_item = cast(list[float], compliance_item_data)

            compliance.append(compliance_item)


        inertia = []
        _inertia = d.pop("inertia")
        for inertia_item_data in (_inertia):
            inertia_item = cast(list[float], inertia_item_data)

            inertia.append(inertia_item)


        kinetic_energy = d.pop("kinetic_energy")

        potential_energy = d.pop("potential_energy")

        reference_point = cast(list[float], d.pop("reference_point", UNSET))


        direct_magnitudes = cls(
            compliance=compliance,
            inertia=inertia,
            kinetic_energy=kinetic_energy,
            potential_energy=potential_energy,
            reference_point=reference_point,
        )

        return direct_magnitudes


from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="NormsView")



@_attrs_define
class NormsView:
    """ The norms (§4.1): `M`, `C` as row-major 6×6 matrices and the derived lengths and energies.

        Attributes:
            compliance (list[list[float]]): Compliance `C` (row-major 6×6).
            inertia (list[list[float]]): Inertia `M` (row-major 6×6).
            kinetic_energy (float): Kinetic energy per unit twist `E_kin` (J).
            potential_energy (float): Potential energy per wrench DOF `E_pot` (J).
            reference_point (list[float]): The point the norms are reduced to (object frame, m).
            twist_length (float): Twist length `l_t` (m).
            wrench_length (float): Wrench length `l_w` (m).
     """

    compliance: list[list[float]]
    inertia: list[list[float]]
    kinetic_energy: float
    potential_energy: float
    reference_point: list[float]
    twist_length: float
    wrench_length: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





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

        reference_point = self.reference_point



        twist_length = self.twist_length

        wrench_length = self.wrench_length


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "compliance": compliance,
            "inertia": inertia,
            "kinetic_energy": kinetic_energy,
            "potential_energy": potential_energy,
            "reference_point": reference_point,
            "twist_length": twist_length,
            "wrench_length": wrench_length,
        })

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

        reference_point = cast(list[float], d.pop("reference_point"))


        twist_length = d.pop("twist_length")

        wrench_length = d.pop("wrench_length")

        norms_view = cls(
            compliance=compliance,
            inertia=inertia,
            kinetic_energy=kinetic_energy,
            potential_energy=potential_energy,
            reference_point=reference_point,
            twist_length=twist_length,
            wrench_length=wrench_length,
        )


        norms_view.additional_properties = d
        return norms_view

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties

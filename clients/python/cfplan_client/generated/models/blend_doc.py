from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.subspaces import Subspaces
  from ..models.wrench import Wrench





T = TypeVar("T", bound="BlendDoc")



@_attrs_define
class BlendDoc:
    """ The blend of the controller's strategies at a CF transition (the library's
    `task_generator::Blend`, paper ref [11]). A conforming controller commands
    `t_c = weight · t_c(setpoint's subspaces, wrench) + (1 − weight) · t_c(blend's subspaces,
    wrench)`, both by the hybrid control law with the setpoint's pose and twist and the same
    measurements. `weight` rises smoothly from 0 at the CF's start to 1 at the window's end
    (`s(u) = 10u³ − 15u⁴ + 6u⁵`), so the commanded twist does not step at the transition.

        Attributes:
            subspaces (Subspaces): The wrench-controlled subspace `W` and the twist-controlled subspace `T` (eqs 25–30):
                `dim_wrench` wrench directions `[f; τ]` and `dim_twist = 6 − dim_wrench` twist directions
                `[v; ω]`, expressed in `frame` and reduced to `ref_point`.
            weight (float): Weight `α` of the setpoint's own subspaces and wrench.
            wrench (Wrench): A wrench `w = [f; τ]` (paper eq 2) with its frame and reference point.
     """

    subspaces: Subspaces
    weight: float
    wrench: Wrench
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.subspaces import Subspaces # noqa: PLC0415
        from ..models.wrench import Wrench # noqa: PLC0415
        subspaces = self.subspaces.to_dict()

        weight = self.weight

        wrench = self.wrench.to_dict()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "subspaces": subspaces,
            "weight": weight,
            "wrench": wrench,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.subspaces import Subspaces # noqa: PLC0415
        from ..models.wrench import Wrench # noqa: PLC0415
        d = dict(src_dict)
        subspaces = Subspaces.from_dict(d.pop("subspaces"))




        weight = d.pop("weight")

        wrench = Wrench.from_dict(d.pop("wrench"))




        blend_doc = cls(
            subspaces=subspaces,
            weight=weight,
            wrench=wrench,
        )


        blend_doc.additional_properties = d
        return blend_doc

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

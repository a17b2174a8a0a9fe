from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.frame import Frame
from typing import cast






T = TypeVar("T", bound="Subspaces")



@_attrs_define
class Subspaces:
    """ The wrench-controlled subspace `W` and the twist-controlled subspace `T` (eqs 25–30):
    `dim_wrench` wrench directions `[f; τ]` and `dim_twist = 6 − dim_wrench` twist directions
    `[v; ω]`, expressed in `frame` and reduced to `ref_point`.

        Attributes:
            dim_twist (int): `dim T = 6 − dim W`.
            dim_wrench (int): `h = dim W`, the contact strength (eq 24).
            frame (Frame): A coordinate frame that a twist or wrench can be expressed in.

                cfplan's task frame is [`Frame::Environment`]: setpoints, desired and measured twists and
                wrenches are expressed there unless a type says otherwise.
            ref_point (list[float]): The reference point `[x, y, z]` (m) both bases are reduced to, in `frame` coordinates.
            twist_basis (list[list[float]]): The basis of `T`: `dim_twist` twists `[vx, vy, vz, ωx, ωy, ωz]`.
            wrench_basis (list[list[float]]): The basis of `W`: `dim_wrench` wrenches `[fx, fy, fz, τx, τy, τz]`.
     """

    dim_twist: int
    dim_wrench: int
    frame: Frame
    ref_point: list[float]
    twist_basis: list[list[float]]
    wrench_basis: list[list[float]]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        dim_twist = self.dim_twist

        dim_wrench = self.dim_wrench

        frame = self.frame.value

        ref_point = self.ref_point



        twist_basis = []
        for twist_basis_item_data in self.twist_basis:
            twist_basis_item = twist_basis_item_data


            twist_basis.append(twist_basis_item)



        wrench_basis = []
        for wrench_basis_item_data in self.wrench_basis:
            wrench_basis_item = wrench_basis_item_data


            wrench_basis.append(wrench_basis_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "dim_twist": dim_twist,
            "dim_wrench": dim_wrench,
            "frame": frame,
            "ref_point": ref_point,
            "twist_basis": twist_basis,
            "wrench_basis": wrench_basis,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        dim_twist = d.pop("dim_twist")

        dim_wrench = d.pop("dim_wrench")

        frame = Frame(d.pop("frame"))




        ref_point = cast(list[float], d.pop("ref_point"))


        twist_basis = []
        _twist_basis = d.pop("twist_basis")
        for twist_basis_item_data in (_twist_basis):
            twist_basis_item = cast(list[float], twist_basis_item_data)

            twist_basis.append(twist_basis_item)


        wrench_basis = []
        _wrench_basis = d.pop("wrench_basis")
        for wrench_basis_item_data in (_wrench_basis):
            wrench_basis_item = cast(list[float], wrench_basis_item_data)

            wrench_basis.append(wrench_basis_item)


        subspaces = cls(
            dim_twist=dim_twist,
            dim_wrench=dim_wrench,
            frame=frame,
            ref_point=ref_point,
            twist_basis=twist_basis,
            wrench_basis=wrench_basis,
        )


        subspaces.additional_properties = d
        return subspaces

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

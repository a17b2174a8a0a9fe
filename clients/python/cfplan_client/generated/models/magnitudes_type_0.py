from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.indirect_magnitudes import IndirectMagnitudes





T = TypeVar("T", bound="MagnitudesType0")



@_attrs_define
class MagnitudesType0:
    """ §4.1.2 (eqs 6–11).

        Attributes:
            indirect (IndirectMagnitudes): Indirect specification of the norms (eqs 6–11, 45–48); every magnitude is
                positive.
     """

    indirect: IndirectMagnitudes





    def to_dict(self) -> dict[str, Any]:
        from ..models.indirect_magnitudes import IndirectMagnitudes # noqa: PLC0415
        indirect = self.indirect.to_dict()


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "indirect": indirect,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.indirect_magnitudes import IndirectMagnitudes # noqa: PLC0415
        d = dict(src_dict)
        indirect = IndirectMagnitudes.from_dict(d.pop("indirect"))




        magnitudes_type_0 = cls(
            indirect=indirect,
        )

        return magnitudes_type_0


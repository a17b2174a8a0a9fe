from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.direct_magnitudes import DirectMagnitudes





T = TypeVar("T", bound="MagnitudesType1")



@_attrs_define
class MagnitudesType1:
    """ §4.1.1.

        Attributes:
            direct (DirectMagnitudes): Direct specification of the norms (§4.1.1): symmetric positive definite 6×6 matrices.
     """

    direct: DirectMagnitudes





    def to_dict(self) -> dict[str, Any]:
        from ..models.direct_magnitudes import DirectMagnitudes # noqa: PLC0415
        direct = self.direct.to_dict()


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "direct": direct,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.direct_magnitudes import DirectMagnitudes # noqa: PLC0415
        d = dict(src_dict)
        direct = DirectMagnitudes.from_dict(d.pop("direct"))




        magnitudes_type_1 = cls(
            direct=direct,
        )

        return magnitudes_type_1


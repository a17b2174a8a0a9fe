from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.replan_reason import ReplanReason
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.pose_input import PoseInput
  from ..models.principal_contact_spec import PrincipalContactSpec





T = TypeVar("T", bound="ReplanRequest")



@_attrs_define
class ReplanRequest:
    """ The body of `POST /v1/executions/{id}/replan`. Poses are of the moving object in the task
    frame (the nominal fixed model's frame), as everywhere in the API.

        Attributes:
            cf (list[PrincipalContactSpec]): The recognised CF, as typed principal contacts (feature ids or face names), of
                the
                executed task's models.
            pose (PoseInput): A pose as a request may give it: as [`PoseDoc`] (`Pose`), or with the orientation in the
                earlier array form `[qx, qy, qz, qw]` (still accepted; responses always use the object).
            fixed_pose (None | PoseInput | Unset):
            reason (None | ReplanReason | Unset):
            t (float | None | Unset): When (s, the run's simulated or controller time) the executor decided to replan
                (default 0).
     """

    cf: list[PrincipalContactSpec]
    pose: PoseInput
    fixed_pose: None | PoseInput | Unset = UNSET
    reason: None | ReplanReason | Unset = UNSET
    t: float | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.pose_input import PoseInput # noqa: PLC0415
        from ..models.principal_contact_spec import PrincipalContactSpec # noqa: PLC0415
        cf = []
        for cf_item_data in self.cf:
            cf_item = cf_item_data.to_dict()
            cf.append(cf_item)



        pose = self.pose.to_dict()

        fixed_pose: dict[str, Any] | None | Unset
        if isinstance(self.fixed_pose, Unset):
            fixed_pose = UNSET
        elif isinstance(self.fixed_pose, PoseInput):
            fixed_pose = self.fixed_pose.to_dict()
        else:
            fixed_pose = self.fixed_pose

        reason: None | str | Unset
        if isinstance(self.reason, Unset):
            reason = UNSET
        elif isinstance(self.reason, ReplanReason):
            reason = self.reason.value
        else:
            reason = self.reason

        t: float | None | Unset
        if isinstance(self.t, Unset):
            t = UNSET
        else:
            t = self.t


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "cf": cf,
            "pose": pose,
        })
        if fixed_pose is not UNSET:
            field_dict["fixed_pose"] = fixed_pose
        if reason is not UNSET:
            field_dict["reason"] = reason
        if t is not UNSET:
            field_dict["t"] = t

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.pose_input import PoseInput # noqa: PLC0415
        from ..models.principal_contact_spec import PrincipalContactSpec # noqa: PLC0415
        d = dict(src_dict)
        cf = []
        _cf = d.pop("cf")
        for cf_item_data in (_cf):
            cf_item = PrincipalContactSpec.from_dict(cf_item_data)



            cf.append(cf_item)


        pose = PoseInput.from_dict(d.pop("pose"))




        def _parse_fixed_pose(data: object) -> None | PoseInput | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                fixed_pose_type_0 = PoseInput.from_dict(data)



                return fixed_pose_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | PoseInput | Unset, data)

        fixed_pose = _parse_fixed_pose(d.pop("fixed_pose", UNSET))


        def _parse_reason(data: object) -> None | ReplanReason | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                reason_type_0 = ReplanReason(data)



                return reason_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | ReplanReason | Unset, data)

        reason = _parse_reason(d.pop("reason", UNSET))


        def _parse_t(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        t = _parse_t(d.pop("t", UNSET))


        replan_request = cls(
            cf=cf,
            pose=pose,
            fixed_pose=fixed_pose,
            reason=reason,
            t=t,
        )

        return replan_request


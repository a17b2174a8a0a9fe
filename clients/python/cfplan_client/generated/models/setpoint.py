from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.blend_doc import BlendDoc
  from ..models.guard_doc import GuardDoc
  from ..models.header import Header
  from ..models.pose import Pose
  from ..models.settle_doc import SettleDoc
  from ..models.subspaces import Subspaces
  from ..models.twist import Twist
  from ..models.wrench import Wrench





T = TypeVar("T", bound="Setpoint")



@_attrs_define
class Setpoint:
    """ One setpoint (the documentation of the library's `Setpoint` JSON): desired pose, twist,
    wrench and the force/velocity subspaces of one controller tick, and the holds the stream
    states. Everything is expressed in the task (environment) frame; each screw carries its
    reference point.

    **Clock semantics.** `t` is the planned time. A conforming executor takes each setpoint
    when its stream clock reaches `t`, except while a hold is open: at the end of a segment
    whose setpoints carry a `guard` (the object not yet in `guard.until_cf`), and at the end of
    a CF whose last setpoints carry a `settle` (the force error in W not yet under
    `settle.tolerance` for `settle.dwell_s`), it tracks the last setpoint with zero twist and
    holds the stream clock, until the condition holds or `max_wait_s` has passed. Everything
    after shifts by the hold. `seq` is the stream index: `?from=SEQ` resumes at the same
    setpoint whatever the holds were.

    **Smoothness.** Within a segment the pose follows the segment's screw with the
    minimum-jerk profile `s(u) = 10u³ − 15u⁴ + 6u⁵`: `twist` is zero at every planned pose and
    continuous, with bounded jerk; at a CF transition the first setpoints carry a `blend`.

        Attributes:
            cf (int): Contact formation index (that of `X_{i+1}`).
            header (Header): When a record holds and in which frame its pose, twists and wrenches are expressed.

                * `stamp` (s): the record's time since the start of its task. For a setpoint it is the
                  *planned* time `t` (the setpoint's own `t`; an executor that holds the stream takes it
                  later, see the setpoint's clock semantics). For a telemetry record it is the simulated
                  (or measured) time of the tick, the record's `t`.
                * `frame_id`: the frame the record's pose is relative to and its twists and wrenches are
                  expressed in (cfplan's task frame, [`Frame::Environment`]); the reference point of each
                  twist and wrench is carried by the screw itself (`ref_point`).
            pose (Pose): A pose `X = [R p; 0 1]` (paper eq 1) as JSON: the object frame relative to the task
                (environment) frame. The position is an array like every 3-vector of the API; the
                orientation is a ROS geometry_msgs quaternion `{x, y, z, w}`.
            segment (int): Path segment index `i` (the segment `X_i → X_{i+1}`).
            seq (int): Sequence number, 0-based.
            subspaces (Subspaces): The wrench-controlled subspace `W` and the twist-controlled subspace `T` (eqs 25–30):
                `dim_wrench` wrench directions `[f; τ]` and `dim_twist = 6 − dim_wrench` twist directions
                `[v; ω]`, expressed in `frame` and reduced to `ref_point`.
            t (float): Time since the start (s).
            twist (Twist): A twist `t = [v; ω]` (paper eq 3) with its frame and reference point.
            wrench (Wrench): A wrench `w = [f; τ]` (paper eq 2) with its frame and reference point.
            blend (BlendDoc | None | Unset):
            guard (GuardDoc | None | Unset):
            settle (None | SettleDoc | Unset):
     """

    cf: int
    header: Header
    pose: Pose
    segment: int
    seq: int
    subspaces: Subspaces
    t: float
    twist: Twist
    wrench: Wrench
    blend: BlendDoc | None | Unset = UNSET
    guard: GuardDoc | None | Unset = UNSET
    settle: None | SettleDoc | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.blend_doc import BlendDoc # noqa: PLC0415
        from ..models.guard_doc import GuardDoc # noqa: PLC0415
        from ..models.header import Header # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.settle_doc import SettleDoc # noqa: PLC0415
        from ..models.subspaces import Subspaces # noqa: PLC0415
        from ..models.twist import Twist # noqa: PLC0415
        from ..models.wrench import Wrench # noqa: PLC0415
        cf = self.cf

        header = self.header.to_dict()

        pose = self.pose.to_dict()

        segment = self.segment

        seq = self.seq

        subspaces = self.subspaces.to_dict()

        t = self.t

        twist = self.twist.to_dict()

        wrench = self.wrench.to_dict()

        blend: dict[str, Any] | None | Unset
        if isinstance(self.blend, Unset):
            blend = UNSET
        elif isinstance(self.blend, BlendDoc):
            blend = self.blend.to_dict()
        else:
            blend = self.blend

        guard: dict[str, Any] | None | Unset
        if isinstance(self.guard, Unset):
            guard = UNSET
        elif isinstance(self.guard, GuardDoc):
            guard = self.guard.to_dict()
        else:
            guard = self.guard

        settle: dict[str, Any] | None | Unset
        if isinstance(self.settle, Unset):
            settle = UNSET
        elif isinstance(self.settle, SettleDoc):
            settle = self.settle.to_dict()
        else:
            settle = self.settle


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "cf": cf,
            "header": header,
            "pose": pose,
            "segment": segment,
            "seq": seq,
            "subspaces": subspaces,
            "t": t,
            "twist": twist,
            "wrench": wrench,
        })
        if blend is not UNSET:
            field_dict["blend"] = blend
        if guard is not UNSET:
            field_dict["guard"] = guard
        if settle is not UNSET:
            field_dict["settle"] = settle

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.blend_doc import BlendDoc # noqa: PLC0415
        from ..models.guard_doc import GuardDoc # noqa: PLC0415
        from ..models.header import Header # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.settle_doc import SettleDoc # noqa: PLC0415
        from ..models.subspaces import Subspaces # noqa: PLC0415
        from ..models.twist import Twist # noqa: PLC0415
        from ..models.wrench import Wrench # noqa: PLC0415
        d = dict(src_dict)
        cf = d.pop("cf")

        header = Header.from_dict(d.pop("header"))




        pose = Pose.from_dict(d.pop("pose"))




        segment = d.pop("segment")

        seq = d.pop("seq")

        subspaces = Subspaces.from_dict(d.pop("subspaces"))




        t = d.pop("t")

        twist = Twist.from_dict(d.pop("twist"))




        wrench = Wrench.from_dict(d.pop("wrench"))




        def _parse_blend(data: object) -> BlendDoc | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                blend_type_0 = BlendDoc.from_dict(data)



                return blend_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BlendDoc | None | Unset, data)

        blend = _parse_blend(d.pop("blend", UNSET))


        def _parse_guard(data: object) -> GuardDoc | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                guard_type_0 = GuardDoc.from_dict(data)



                return guard_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(GuardDoc | None | Unset, data)

        guard = _parse_guard(d.pop("guard", UNSET))


        def _parse_settle(data: object) -> None | SettleDoc | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                settle_type_0 = SettleDoc.from_dict(data)



                return settle_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | SettleDoc | Unset, data)

        settle = _parse_settle(d.pop("settle", UNSET))


        setpoint = cls(
            cf=cf,
            header=header,
            pose=pose,
            segment=segment,
            seq=seq,
            subspaces=subspaces,
            t=t,
            twist=twist,
            wrench=wrench,
            blend=blend,
            guard=guard,
            settle=settle,
        )


        setpoint.additional_properties = d
        return setpoint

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

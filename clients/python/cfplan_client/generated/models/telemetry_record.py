from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.header import Header
  from ..models.pose import Pose
  from ..models.telemetry_cf import TelemetryCf
  from ..models.twist import Twist
  from ..models.wrench import Wrench





T = TypeVar("T", bound="TelemetryRecord")



@_attrs_define
class TelemetryRecord:
    """ One control tick, in the same layout as a setpoint: a ROS-style `Header` (`stamp` = `t`,
    `frame_id` = the task frame), the pose as `{position, orientation: {x, y, z, w}}`, twists
    as `{linear, angular, frame, ref_point}` and wrenches as `{force, torque, frame, ref_point}`
    (environment on object). The measured and desired twists and wrenches are reduced to the
    setpoint's working point (`subspaces.ref_point`), each carrying it.

    `cfplan execute` posts these (every field) to `POST /v1/executions/{id}/telemetry`, and
    `GET /v1/executions/{id}/telemetry` serves the records as posted (OpenAPI schema
    `TelemetryRecord`).

        Attributes:
            command (Twist): A twist `t = [v; ω]` (paper eq 3) with its frame and reference point.
            connected (bool): The setpoint stream was connected.
            contact_count (int): Active contact points in the simulation.
            desired_twist (Twist): A twist `t = [v; ω]` (paper eq 3) with its frame and reference point.
            desired_wrench (Wrench): A wrench `w = [f; τ]` (paper eq 2) with its frame and reference point.
            guarded (bool): A guarded transition held the setpoint this tick.
            header (Header): When a record holds and in which frame its pose, twists and wrenches are expressed.

                * `stamp` (s): the record's time since the start of its task. For a setpoint it is the
                  *planned* time `t` (the setpoint's own `t`; an executor that holds the stream takes it
                  later, see the setpoint's clock semantics). For a telemetry record it is the simulated
                  (or measured) time of the tick, the record's `t`.
                * `frame_id`: the frame the record's pose is relative to and its twists and wrenches are
                  expressed in (cfplan's task frame, [`Frame::Environment`]); the reference point of each
                  twist and wrench is carried by the screw itself (`ref_point`).
            penetration (float): Deepest penetration of the simulated contact (m).
            planned_cf (TelemetryCf): A contact formation in a telemetry record, typed as in the task summary's CFs
                (`CfSummary`): its index among the task's CFs, its label and its principal contacts
                `{kind, moving, fixed}` with feature ids.
            pose (Pose): A pose `X = [R p; 0 1]` (paper eq 1) as JSON: the object frame relative to the task
                (environment) frame. The position is an array like every 3-vector of the API; the
                orientation is a ROS geometry_msgs quaternion `{x, y, z, w}`.
            pose_error (Twist): A twist `t = [v; ω]` (paper eq 3) with its frame and reference point.
            seq (int): Sequence number of the setpoint used.
            setpoint_t (float): The setpoint's time (s): lags `t` while a setpoint is held.
            stopped (bool): The arm was stopped this tick (watchdog or lost connection).
            t (float): Simulated time (s).
            tick (int): Tick number, 0-based, unique in the run (a held setpoint repeats `seq`, not `tick`).
            twist (Twist): A twist `t = [v; ω]` (paper eq 3) with its frame and reference point.
            wrench (Wrench): A wrench `w = [f; τ]` (paper eq 2) with its frame and reference point.
            wrench_error_in_w (Wrench): A wrench `w = [f; τ]` (paper eq 2) with its frame and reference point.
            wrench_in_w (Wrench): A wrench `w = [f; τ]` (paper eq 2) with its frame and reference point.
            achieved_cf (None | TelemetryCf | Unset):
            achieved_matches (bool | None | Unset): Whether the recognised CF is the planned one (when recognition ran).
     """

    command: Twist
    connected: bool
    contact_count: int
    desired_twist: Twist
    desired_wrench: Wrench
    guarded: bool
    header: Header
    penetration: float
    planned_cf: TelemetryCf
    pose: Pose
    pose_error: Twist
    seq: int
    setpoint_t: float
    stopped: bool
    t: float
    tick: int
    twist: Twist
    wrench: Wrench
    wrench_error_in_w: Wrench
    wrench_in_w: Wrench
    achieved_cf: None | TelemetryCf | Unset = UNSET
    achieved_matches: bool | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.header import Header # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.telemetry_cf import TelemetryCf # noqa: PLC0415
        from ..models.twist import Twist # noqa: PLC0415
        from ..models.wrench import Wrench # noqa: PLC0415
        command = self.command.to_dict()

        connected = self.connected

        contact_count = self.contact_count

        desired_twist = self.desired_twist.to_dict()

        desired_wrench = self.desired_wrench.to_dict()

        guarded = self.guarded

        header = self.header.to_dict()

        penetration = self.penetration

        planned_cf = self.planned_cf.to_dict()

        pose = self.pose.to_dict()

        pose_error = self.pose_error.to_dict()

        seq = self.seq

        setpoint_t = self.setpoint_t

        stopped = self.stopped

        t = self.t

        tick = self.tick

        twist = self.twist.to_dict()

        wrench = self.wrench.to_dict()

        wrench_error_in_w = self.wrench_error_in_w.to_dict()

        wrench_in_w = self.wrench_in_w.to_dict()

        achieved_cf: dict[str, Any] | None | Unset
        if isinstance(self.achieved_cf, Unset):
            achieved_cf = UNSET
        elif isinstance(self.achieved_cf, TelemetryCf):
            achieved_cf = self.achieved_cf.to_dict()
        else:
            achieved_cf = self.achieved_cf

        achieved_matches: bool | None | Unset
        if isinstance(self.achieved_matches, Unset):
            achieved_matches = UNSET
        else:
            achieved_matches = self.achieved_matches


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "command": command,
            "connected": connected,
            "contact_count": contact_count,
            "desired_twist": desired_twist,
            "desired_wrench": desired_wrench,
            "guarded": guarded,
            "header": header,
            "penetration": penetration,
            "planned_cf": planned_cf,
            "pose": pose,
            "pose_error": pose_error,
            "seq": seq,
            "setpoint_t": setpoint_t,
            "stopped": stopped,
            "t": t,
            "tick": tick,
            "twist": twist,
            "wrench": wrench,
            "wrench_error_in_w": wrench_error_in_w,
            "wrench_in_w": wrench_in_w,
        })
        if achieved_cf is not UNSET:
            field_dict["achieved_cf"] = achieved_cf
        if achieved_matches is not UNSET:
            field_dict["achieved_matches"] = achieved_matches

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.header import Header # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.telemetry_cf import TelemetryCf # noqa: PLC0415
        from ..models.twist import Twist # noqa: PLC0415
        from ..models.wrench import Wrench # noqa: PLC0415
        d = dict(src_dict)
        command = Twist.from_dict(d.pop("command"))




        connected = d.pop("connected")

        contact_count = d.pop("contact_count")

        desired_twist = Twist.from_dict(d.pop("desired_twist"))




        desired_wrench = Wrench.from_dict(d.pop("desired_wrench"))




        guarded = d.pop("guarded")

        header = Header.from_dict(d.pop("header"))




        penetration = d.pop("penetration")

        planned_cf = TelemetryCf.from_dict(d.pop("planned_cf"))




        pose = Pose.from_dict(d.pop("pose"))




        pose_error = Twist.from_dict(d.pop("pose_error"))




        seq = d.pop("seq")

        setpoint_t = d.pop("setpoint_t")

        stopped = d.pop("stopped")

        t = d.pop("t")

        tick = d.pop("tick")

        twist = Twist.from_dict(d.pop("twist"))




        wrench = Wrench.from_dict(d.pop("wrench"))




        wrench_error_in_w = Wrench.from_dict(d.pop("wrench_error_in_w"))




        wrench_in_w = Wrench.from_dict(d.pop("wrench_in_w"))




        def _parse_achieved_cf(data: object) -> None | TelemetryCf | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                achieved_cf_type_0 = TelemetryCf.from_dict(data)



                return achieved_cf_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | TelemetryCf | Unset, data)

        achieved_cf = _parse_achieved_cf(d.pop("achieved_cf", UNSET))


        def _parse_achieved_matches(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        achieved_matches = _parse_achieved_matches(d.pop("achieved_matches", UNSET))


        telemetry_record = cls(
            command=command,
            connected=connected,
            contact_count=contact_count,
            desired_twist=desired_twist,
            desired_wrench=desired_wrench,
            guarded=guarded,
            header=header,
            penetration=penetration,
            planned_cf=planned_cf,
            pose=pose,
            pose_error=pose_error,
            seq=seq,
            setpoint_t=setpoint_t,
            stopped=stopped,
            t=t,
            tick=tick,
            twist=twist,
            wrench=wrench,
            wrench_error_in_w=wrench_error_in_w,
            wrench_in_w=wrench_in_w,
            achieved_cf=achieved_cf,
            achieved_matches=achieved_matches,
        )


        telemetry_record.additional_properties = d
        return telemetry_record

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

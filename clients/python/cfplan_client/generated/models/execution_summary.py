from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.cf_report import CfReport
  from ..models.run_replan import RunReplan





T = TypeVar("T", bound="ExecutionSummary")



@_attrs_define
class ExecutionSummary:
    """ The run summary an executor reports with its finish (the JSON of
    `executor::RunSummary`). The server checks the types of the fields it knows and keeps
    the summary as sent; fields are optional so that executors of other versions are heard.
    Numbers that are undefined for a run (an RMS over no samples) are `null`.

        Attributes:
            achieved_sequence (list[str] | Unset): The sequence of distinct CFs recognised (consecutive repeats and
                transients merged).
            all_reached (bool | Unset): Whether every planned CF was reached.
            cfs (list[CfReport] | Unset): Per planned CF, in path order (only CFs the stream reached).
            goal_reached (bool | Unset): Whether the goal CF (the last planned one, of the last plan followed) was reached.
            guarded_ticks (int | Unset): Ticks with a guarded hold.
            max_force (float | None | Unset): Largest measured force (N).
            max_penetration (float | None | Unset): Deepest penetration over the run (m).
            replans (list[RunReplan] | Unset): The replans of the run, in order.
            sequence_as_planned (bool | Unset): Whether `achieved_sequence` is the planned CF sequence.
            sim_time (float | Unset): Simulated time (s).
            stopped_ticks (int | Unset): Ticks with the arm stopped (watchdog or lost connection).
            ticks (int | Unset): Control ticks run.
            transients (list[list[float | str]] | Unset):
            wall_time (float | Unset): Wall-clock time of the loop (s).
     """

    achieved_sequence: list[str] | Unset = UNSET
    all_reached: bool | Unset = UNSET
    cfs: list[CfReport] | Unset = UNSET
    goal_reached: bool | Unset = UNSET
    guarded_ticks: int | Unset = UNSET
    max_force: float | None | Unset = UNSET
    max_penetration: float | None | Unset = UNSET
    replans: list[RunReplan] | Unset = UNSET
    sequence_as_planned: bool | Unset = UNSET
    sim_time: float | Unset = UNSET
    stopped_ticks: int | Unset = UNSET
    ticks: int | Unset = UNSET
    transients: list[list[float | str]] | Unset = UNSET
    wall_time: float | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.cf_report import CfReport # noqa: PLC0415
        from ..models.run_replan import RunReplan # noqa: PLC0415
        achieved_sequence: list[str] | Unset = UNSET
        if not isinstance(self.achieved_sequence, Unset):
            achieved_sequence = self.achieved_sequence



        all_reached = self.all_reached

        cfs: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.cfs, Unset):
            cfs = []
            for cfs_item_data in self.cfs:
                cfs_item = cfs_item_data.to_dict()
                cfs.append(cfs_item)



        goal_reached = self.goal_reached

        guarded_ticks = self.guarded_ticks

        max_force: float | None | Unset
        if isinstance(self.max_force, Unset):
            max_force = UNSET
        else:
            max_force = self.max_force

        max_penetration: float | None | Unset
        if isinstance(self.max_penetration, Unset):
            max_penetration = UNSET
        else:
            max_penetration = self.max_penetration

        replans: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.replans, Unset):
            replans = []
            for replans_item_data in self.replans:
                replans_item = replans_item_data.to_dict()
                replans.append(replans_item)



        sequence_as_planned = self.sequence_as_planned

        sim_time = self.sim_time

        stopped_ticks = self.stopped_ticks

        ticks = self.ticks

        transients: list[list[float | str]] | Unset = UNSET
        if not isinstance(self.transients, Unset):
            transients = []
            for transients_item_data in self.transients:
                transients_item = []
                for transients_item_item_data in transients_item_data:
                    transients_item_item: float | str
                    transients_item_item = transients_item_item_data
                    transients_item.append(transients_item_item)


                transients.append(transients_item)



        wall_time = self.wall_time


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
        })
        if achieved_sequence is not UNSET:
            field_dict["achieved_sequence"] = achieved_sequence
        if all_reached is not UNSET:
            field_dict["all_reached"] = all_reached
        if cfs is not UNSET:
            field_dict["cfs"] = cfs
        if goal_reached is not UNSET:
            field_dict["goal_reached"] = goal_reached
        if guarded_ticks is not UNSET:
            field_dict["guarded_ticks"] = guarded_ticks
        if max_force is not UNSET:
            field_dict["max_force"] = max_force
        if max_penetration is not UNSET:
            field_dict["max_penetration"] = max_penetration
        if replans is not UNSET:
            field_dict["replans"] = replans
        if sequence_as_planned is not UNSET:
            field_dict["sequence_as_planned"] = sequence_as_planned
        if sim_time is not UNSET:
            field_dict["sim_time"] = sim_time
        if stopped_ticks is not UNSET:
            field_dict["stopped_ticks"] = stopped_ticks
        if ticks is not UNSET:
            field_dict["ticks"] = ticks
        if transients is not UNSET:
            field_dict["transients"] = transients
        if wall_time is not UNSET:
            field_dict["wall_time"] = wall_time

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.cf_report import CfReport # noqa: PLC0415
        from ..models.run_replan import RunReplan # noqa: PLC0415
        d = dict(src_dict)
        achieved_sequence = cast(list[str], d.pop("achieved_sequence", UNSET))


        all_reached = d.pop("all_reached", UNSET)

        _cfs = d.pop("cfs", UNSET)
        cfs: list[CfReport] | Unset = UNSET
        if _cfs is not UNSET:
            cfs = []
            for cfs_item_data in _cfs:
                cfs_item = CfReport.from_dict(cfs_item_data)



                cfs.append(cfs_item)


        goal_reached = d.pop("goal_reached", UNSET)

        guarded_ticks = d.pop("guarded_ticks", UNSET)

        def _parse_max_force(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        max_force = _parse_max_force(d.pop("max_force", UNSET))


        def _parse_max_penetration(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        max_penetration = _parse_max_penetration(d.pop("max_penetration", UNSET))


        _replans = d.pop("replans", UNSET)
        replans: list[RunReplan] | Unset = UNSET
        if _replans is not UNSET:
            replans = []
            for replans_item_data in _replans:
                replans_item = RunReplan.from_dict(replans_item_data)



                replans.append(replans_item)


        sequence_as_planned = d.pop("sequence_as_planned", UNSET)

        sim_time = d.pop("sim_time", UNSET)

        stopped_ticks = d.pop("stopped_ticks", UNSET)

        ticks = d.pop("ticks", UNSET)

        _transients = d.pop("transients", UNSET)
        transients: list[list[float | str]] | Unset = UNSET
        if _transients is not UNSET:
            transients = []
            for transients_item_data in _transients:
                transients_item = []
                _transients_item = transients_item_data
                for transients_item_item_data in (_transients_item):
                    def _parse_transients_item_item(data: object) -> float | str:
                        return cast(float | str, data)

                    transients_item_item = _parse_transients_item_item(transients_item_item_data)

                    transients_item.append(transients_item_item)

                transients.append(transients_item)


        wall_time = d.pop("wall_time", UNSET)

        execution_summary = cls(
            achieved_sequence=achieved_sequence,
            all_reached=all_reached,
            cfs=cfs,
            goal_reached=goal_reached,
            guarded_ticks=guarded_ticks,
            max_force=max_force,
            max_penetration=max_penetration,
            replans=replans,
            sequence_as_planned=sequence_as_planned,
            sim_time=sim_time,
            stopped_ticks=stopped_ticks,
            ticks=ticks,
            transients=transients,
            wall_time=wall_time,
        )


        execution_summary.additional_properties = d
        return execution_summary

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

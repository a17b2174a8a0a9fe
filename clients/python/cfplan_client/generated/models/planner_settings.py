from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.step_settings import StepSettings





T = TypeVar("T", bound="PlannerSettings")



@_attrs_define
class PlannerSettings:
    """ Planner settings of a planning task.

        Attributes:
            approach_gap (float | Unset): Gap (m) before a new contact. At most the scene's size (the larger model
                diagonal).
            prm_samples (int | Unset): Accepted: [1.0, 100000.0] (a bounded roadmap); a task outside it gets 422 with this
                pointer: /planner/prm_samples.
            release_step (float | Unset): Step (m) that releases contacts. At most the scene's size (the larger model
                diagonal).
            seed (int | Unset): Seed of the planner's random choices.
            shortcut_iterations (int | Unset): Accepted: [0.0, 1000000.0] (bounded shortcutting); a task outside it gets 422
                with this pointer: /planner/shortcut_iterations.
            steps (StepSettings | Unset): The planner's step limits Δtrans and Δrot (eqs 43–44).
            time_budget_s (float | Unset): Accepted: [0.0, 60.0] (no longer than the server's --task-budget); a task outside
                it gets 422 with this pointer: /planner/time_budget_s.
     """

    approach_gap: float | Unset = UNSET
    prm_samples: int | Unset = UNSET
    release_step: float | Unset = UNSET
    seed: int | Unset = UNSET
    shortcut_iterations: int | Unset = UNSET
    steps: StepSettings | Unset = UNSET
    time_budget_s: float | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.step_settings import StepSettings # noqa: PLC0415
        approach_gap = self.approach_gap

        prm_samples = self.prm_samples

        release_step = self.release_step

        seed = self.seed

        shortcut_iterations = self.shortcut_iterations

        steps: dict[str, Any] | Unset = UNSET
        if not isinstance(self.steps, Unset):
            steps = self.steps.to_dict()

        time_budget_s = self.time_budget_s


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if approach_gap is not UNSET:
            field_dict["approach_gap"] = approach_gap
        if prm_samples is not UNSET:
            field_dict["prm_samples"] = prm_samples
        if release_step is not UNSET:
            field_dict["release_step"] = release_step
        if seed is not UNSET:
            field_dict["seed"] = seed
        if shortcut_iterations is not UNSET:
            field_dict["shortcut_iterations"] = shortcut_iterations
        if steps is not UNSET:
            field_dict["steps"] = steps
        if time_budget_s is not UNSET:
            field_dict["time_budget_s"] = time_budget_s

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.step_settings import StepSettings # noqa: PLC0415
        d = dict(src_dict)
        approach_gap = d.pop("approach_gap", UNSET)

        prm_samples = d.pop("prm_samples", UNSET)

        release_step = d.pop("release_step", UNSET)

        seed = d.pop("seed", UNSET)

        shortcut_iterations = d.pop("shortcut_iterations", UNSET)

        _steps = d.pop("steps", UNSET)
        steps: StepSettings | Unset
        if isinstance(_steps,  Unset):
            steps = UNSET
        else:
            steps = StepSettings.from_dict(_steps)




        time_budget_s = d.pop("time_budget_s", UNSET)

        planner_settings = cls(
            approach_gap=approach_gap,
            prm_samples=prm_samples,
            release_step=release_step,
            seed=seed,
            shortcut_iterations=shortcut_iterations,
            steps=steps,
            time_budget_s=time_budget_s,
        )

        return planner_settings


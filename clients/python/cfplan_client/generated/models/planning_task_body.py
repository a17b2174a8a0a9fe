from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.generator_settings import GeneratorSettings
  from ..models.graph_settings import GraphSettings
  from ..models.magnitudes_type_0 import MagnitudesType0
  from ..models.magnitudes_type_1 import MagnitudesType1
  from ..models.model_pair_body import ModelPairBody
  from ..models.planner_settings import PlannerSettings
  from ..models.pose_input import PoseInput
  from ..models.principal_contact_spec import PrincipalContactSpec





T = TypeVar("T", bound="PlanningTaskBody")



@_attrs_define
class PlanningTaskBody:
    """ A task that plans from models (`crate::task::PlanningTask`).

        Attributes:
            goal (list[PrincipalContactSpec]): The goal CF.
            magnitudes (MagnitudesType0 | MagnitudesType1): The norms and magnitudes (§4.1): exactly one of `indirect`
                (magnitudes of the twist and
                wrench components, §4.1.2) or `direct` (inertia, compliance and energies, §4.1.1).
            models (ModelPairBody): The two models of a planning task: each a model id (a built-in name such as
                `"cube_0.25"`, or a model stored with `POST /v1/models`) or an inline model.
            start (list[PrincipalContactSpec]): The start CF: its principal contacts (feature ids or face names).
            description (str | Unset): Free text.
            generator (GeneratorSettings | Unset): Settings of the setpoint generator.
            goal_pose (None | PoseInput | Unset):
            graph (GraphSettings | Unset): Contact state graph settings of a planning task.
            name (str | Unset): A name for people.
            planner (PlannerSettings | Unset): Planner settings of a planning task.
            start_pose (None | PoseInput | Unset):
            vias (list[list[PrincipalContactSpec]] | Unset): CFs to pass through, in order.
     """

    goal: list[PrincipalContactSpec]
    magnitudes: MagnitudesType0 | MagnitudesType1
    models: ModelPairBody
    start: list[PrincipalContactSpec]
    description: str | Unset = UNSET
    generator: GeneratorSettings | Unset = UNSET
    goal_pose: None | PoseInput | Unset = UNSET
    graph: GraphSettings | Unset = UNSET
    name: str | Unset = UNSET
    planner: PlannerSettings | Unset = UNSET
    start_pose: None | PoseInput | Unset = UNSET
    vias: list[list[PrincipalContactSpec]] | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.generator_settings import GeneratorSettings # noqa: PLC0415
        from ..models.graph_settings import GraphSettings # noqa: PLC0415
        from ..models.magnitudes_type_0 import MagnitudesType0 # noqa: PLC0415
        from ..models.magnitudes_type_1 import MagnitudesType1 # noqa: PLC0415
        from ..models.model_pair_body import ModelPairBody # noqa: PLC0415
        from ..models.planner_settings import PlannerSettings # noqa: PLC0415
        from ..models.pose_input import PoseInput # noqa: PLC0415
        from ..models.principal_contact_spec import PrincipalContactSpec # noqa: PLC0415
        goal = []
        for goal_item_data in self.goal:
            goal_item = goal_item_data.to_dict()
            goal.append(goal_item)



        magnitudes: dict[str, Any]
        if isinstance(self.magnitudes, MagnitudesType0):
            magnitudes = self.magnitudes.to_dict()
        else:
            magnitudes = self.magnitudes.to_dict()


        models = self.models.to_dict()

        start = []
        for start_item_data in self.start:
            start_item = start_item_data.to_dict()
            start.append(start_item)



        description = self.description

        generator: dict[str, Any] | Unset = UNSET
        if not isinstance(self.generator, Unset):
            generator = self.generator.to_dict()

        goal_pose: dict[str, Any] | None | Unset
        if isinstance(self.goal_pose, Unset):
            goal_pose = UNSET
        elif isinstance(self.goal_pose, PoseInput):
            goal_pose = self.goal_pose.to_dict()
        else:
            goal_pose = self.goal_pose

        graph: dict[str, Any] | Unset = UNSET
        if not isinstance(self.graph, Unset):
            graph = self.graph.to_dict()

        name = self.name

        planner: dict[str, Any] | Unset = UNSET
        if not isinstance(self.planner, Unset):
            planner = self.planner.to_dict()

        start_pose: dict[str, Any] | None | Unset
        if isinstance(self.start_pose, Unset):
            start_pose = UNSET
        elif isinstance(self.start_pose, PoseInput):
            start_pose = self.start_pose.to_dict()
        else:
            start_pose = self.start_pose

        vias: list[list[dict[str, Any]]] | Unset = UNSET
        if not isinstance(self.vias, Unset):
            vias = []
            for vias_item_data in self.vias:
                vias_item = []
                for vias_item_item_data in vias_item_data:
                    vias_item_item = vias_item_item_data.to_dict()
                    vias_item.append(vias_item_item)


                vias.append(vias_item)




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "goal": goal,
            "magnitudes": magnitudes,
            "models": models,
            "start": start,
        })
        if description is not UNSET:
            field_dict["description"] = description
        if generator is not UNSET:
            field_dict["generator"] = generator
        if goal_pose is not UNSET:
            field_dict["goal_pose"] = goal_pose
        if graph is not UNSET:
            field_dict["graph"] = graph
        if name is not UNSET:
            field_dict["name"] = name
        if planner is not UNSET:
            field_dict["planner"] = planner
        if start_pose is not UNSET:
            field_dict["start_pose"] = start_pose
        if vias is not UNSET:
            field_dict["vias"] = vias

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.generator_settings import GeneratorSettings # noqa: PLC0415
        from ..models.graph_settings import GraphSettings # noqa: PLC0415
        from ..models.magnitudes_type_0 import MagnitudesType0 # noqa: PLC0415
        from ..models.magnitudes_type_1 import MagnitudesType1 # noqa: PLC0415
        from ..models.model_pair_body import ModelPairBody # noqa: PLC0415
        from ..models.planner_settings import PlannerSettings # noqa: PLC0415
        from ..models.pose_input import PoseInput # noqa: PLC0415
        from ..models.principal_contact_spec import PrincipalContactSpec # noqa: PLC0415
        d = dict(src_dict)
        goal = []
        _goal = d.pop("goal")
        for goal_item_data in (_goal):
            goal_item = PrincipalContactSpec.from_dict(goal_item_data)



            goal.append(goal_item)


        def _parse_magnitudes(data: object) -> MagnitudesType0 | MagnitudesType1:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_magnitudes_type_0 = MagnitudesType0.from_dict(data)



                return componentsschemas_magnitudes_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_magnitudes_type_1 = MagnitudesType1.from_dict(data)



            return componentsschemas_magnitudes_type_1

        magnitudes = _parse_magnitudes(d.pop("magnitudes"))


        models = ModelPairBody.from_dict(d.pop("models"))




        start = []
        _start = d.pop("start")
        for start_item_data in (_start):
            start_item = PrincipalContactSpec.from_dict(start_item_data)



            start.append(start_item)


        description = d.pop("description", UNSET)

        _generator = d.pop("generator", UNSET)
        generator: GeneratorSettings | Unset
        if isinstance(_generator,  Unset):
            generator = UNSET
        else:
            generator = GeneratorSettings.from_dict(_generator)




        def _parse_goal_pose(data: object) -> None | PoseInput | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                goal_pose_type_0 = PoseInput.from_dict(data)



                return goal_pose_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | PoseInput | Unset, data)

        goal_pose = _parse_goal_pose(d.pop("goal_pose", UNSET))


        _graph = d.pop("graph", UNSET)
        graph: GraphSettings | Unset
        if isinstance(_graph,  Unset):
            graph = UNSET
        else:
            graph = GraphSettings.from_dict(_graph)




        name = d.pop("name", UNSET)

        _planner = d.pop("planner", UNSET)
        planner: PlannerSettings | Unset
        if isinstance(_planner,  Unset):
            planner = UNSET
        else:
            planner = PlannerSettings.from_dict(_planner)




        def _parse_start_pose(data: object) -> None | PoseInput | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                start_pose_type_0 = PoseInput.from_dict(data)



                return start_pose_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | PoseInput | Unset, data)

        start_pose = _parse_start_pose(d.pop("start_pose", UNSET))


        _vias = d.pop("vias", UNSET)
        vias: list[list[PrincipalContactSpec]] | Unset = UNSET
        if _vias is not UNSET:
            vias = []
            for vias_item_data in _vias:
                vias_item = []
                _vias_item = vias_item_data
                for vias_item_item_data in (_vias_item):
                    vias_item_item = PrincipalContactSpec.from_dict(vias_item_item_data)



                    vias_item.append(vias_item_item)

                vias.append(vias_item)


        planning_task_body = cls(
            goal=goal,
            magnitudes=magnitudes,
            models=models,
            start=start,
            description=description,
            generator=generator,
            goal_pose=goal_pose,
            graph=graph,
            name=name,
            planner=planner,
            start_pose=start_pose,
            vias=vias,
        )

        return planning_task_body


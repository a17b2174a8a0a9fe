""" Contains all the data models used in inputs/outputs """

from .blend_doc import BlendDoc
from .cf_report import CfReport
from .cf_summary import CfSummary
from .contact_state_graph import ContactStateGraph
from .contact_state_graph_arc import ContactStateGraphArc
from .contact_state_graph_node import ContactStateGraphNode
from .create_model_units import CreateModelUnits
from .created import Created
from .direct_magnitudes import DirectMagnitudes
from .elementary_contact import ElementaryContact
from .execution_finish import ExecutionFinish
from .execution_finish_status import ExecutionFinishStatus
from .execution_status import ExecutionStatus
from .execution_summary import ExecutionSummary
from .execution_view import ExecutionView
from .explicit_path_task_body import ExplicitPathTaskBody
from .frame import Frame
from .generator_settings import GeneratorSettings
from .graph_format import GraphFormat
from .graph_settings import GraphSettings
from .guard_doc import GuardDoc
from .guard_limits import GuardLimits
from .header import Header
from .health import Health
from .indirect_magnitudes import IndirectMagnitudes
from .magnitudes_type_0 import MagnitudesType0
from .magnitudes_type_1 import MagnitudesType1
from .model_pair_body import ModelPairBody
from .model_view import ModelView
from .norms_view import NormsView
from .path_point import PathPoint
from .path_point_body import PathPointBody
from .path_view import PathView
from .planner_settings import PlannerSettings
from .planning_task_body import PlanningTaskBody
from .polyhedron_data import PolyhedronData
from .polyhedron_data_face_names import PolyhedronDataFaceNames
from .pose import Pose
from .pose_input import PoseInput
from .principal_contact import PrincipalContact
from .principal_contact_spec import PrincipalContactSpec
from .problem import Problem
from .problem_item import ProblemItem
from .quaternion import Quaternion
from .replan_reason import ReplanReason
from .replan_record import ReplanRecord
from .replan_request import ReplanRequest
from .robustness_view import RobustnessView
from .run_replan import RunReplan
from .setpoint import Setpoint
from .setpoint_page import SetpointPage
from .settle_doc import SettleDoc
from .status_event_frame import StatusEventFrame
from .status_event_frame_event import StatusEventFrameEvent
from .step_settings import StepSettings
from .subspaces import Subspaces
from .task_event import TaskEvent
from .task_models_view import TaskModelsView
from .task_page import TaskPage
from .task_status import TaskStatus
from .task_summary import TaskSummary
from .task_view import TaskView
from .telemetry_accepted import TelemetryAccepted
from .telemetry_cf import TelemetryCf
from .telemetry_record import TelemetryRecord
from .telemetry_record_input import TelemetryRecordInput
from .twist import Twist
from .wrench import Wrench

__all__ = (
    "BlendDoc",
    "CfReport",
    "CfSummary",
    "ContactStateGraph",
    "ContactStateGraphArc",
    "ContactStateGraphNode",
    "Created",
    "CreateModelUnits",
    "DirectMagnitudes",
    "ElementaryContact",
    "ExecutionFinish",
    "ExecutionFinishStatus",
    "ExecutionStatus",
    "ExecutionSummary",
    "ExecutionView",
    "ExplicitPathTaskBody",
    "Frame",
    "GeneratorSettings",
    "GraphFormat",
    "GraphSettings",
    "GuardDoc",
    "GuardLimits",
    "Header",
    "Health",
    "IndirectMagnitudes",
    "MagnitudesType0",
    "MagnitudesType1",
    "ModelPairBody",
    "ModelView",
    "NormsView",
    "PathPoint",
    "PathPointBody",
    "PathView",
    "PlannerSettings",
    "PlanningTaskBody",
    "PolyhedronData",
    "PolyhedronDataFaceNames",
    "Pose",
    "PoseInput",
    "PrincipalContact",
    "PrincipalContactSpec",
    "Problem",
    "ProblemItem",
    "Quaternion",
    "ReplanReason",
    "ReplanRecord",
    "ReplanRequest",
    "RobustnessView",
    "RunReplan",
    "Setpoint",
    "SetpointPage",
    "SettleDoc",
    "StatusEventFrame",
    "StatusEventFrameEvent",
    "StepSettings",
    "Subspaces",
    "TaskEvent",
    "TaskModelsView",
    "TaskPage",
    "TaskStatus",
    "TaskSummary",
    "TaskView",
    "TelemetryAccepted",
    "TelemetryCf",
    "TelemetryRecord",
    "TelemetryRecordInput",
    "Twist",
    "Wrench",
)

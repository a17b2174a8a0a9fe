//! Runs of the executor without the server: a fixture task planned and generated in process,
//! its setpoint stream played into [`run_loop`] with the simulated robot centred on the path
//! (as the client does); replanned in process ([`InProcessReplanner`]) when asked to.

use std::sync::{Arc, mpsc};

use cfplan::api::ReplanRequest;
use cfplan::contact::ContactScene;
use cfplan::executor::{
    ExecError, ExecutorConfig, NewPlan, PlannedCf, Replanner, RunSummary, StreamEvent,
    TelemetryRecord, WallClock, run_loop, run_loop_replanning, workspace_centre,
};
use cfplan::model::{Polyhedron, PolyhedronData};
use cfplan::recognition::CandidateGraph;
use cfplan::task::{BUILTIN_MODELS, Planned, PlanningTask, ReplanStart, TaskSpec};
use cfplan::task_generator::Setpoint;

/// A built-in model by name.
pub fn builtin_model(name: &str) -> Polyhedron {
    let text = BUILTIN_MODELS.iter().find(|(n, _)| *n == name).unwrap().1;
    Polyhedron::new(serde_json::from_str::<PolyhedronData>(text).unwrap()).unwrap()
}

/// A task planned once, ready to be executed any number of times.
pub struct PlannedStream {
    /// The cube in the corner (the fixture tasks' models).
    pub scene: ContactScene,
    /// The planned CFs.
    pub planned: Vec<PlannedCf>,
    /// The whole stream.
    pub setpoints: Vec<Setpoint>,
    /// The task's contact state graph as recognition candidates (planning tasks).
    pub graph: Option<Arc<CandidateGraph>>,
}

impl PlannedStream {
    /// Plans and generates `task_json` (a cube-in-the-corner task).
    pub fn of(task_json: &str) -> Self {
        Self::of_spec(&TaskSpec::from_json(task_json).unwrap()).unwrap()
    }

    /// Plans and generates `spec` (a cube-in-the-corner task; its planned CFs are typed
    /// against the nominal models, whose features a moved corner keeps). A planning task's
    /// contact state graph becomes the recogniser's candidates ([`Self::config`]).
    pub fn of_spec(spec: &TaskSpec) -> Result<Self, String> {
        let cancel = cfplan::cancel::CancelToken::default();
        let said = |e: cfplan::task::TaskError| e.to_string();
        let planned_path = spec
            .plan(&|_| None, &cancel, &mut |_, _| {})
            .map_err(said)?;
        let task = spec
            .build_generator(planned_path.document(), &cancel)
            .map_err(said)?;
        let labels = planned_path.document().labels();
        let graph = match &planned_path {
            Planned::Planning(p) => Some(Arc::new(CandidateGraph::from_graph(&p.graph))),
            Planned::Explicit(_) => None,
        };
        let scene = ContactScene::new(builtin_model("cube_0.25"), builtin_model("corner")).unwrap();
        let planned = task
            .cf_spans()
            .iter()
            .map(|s| PlannedCf::new(&labels[s.cf_index], s.dim_wrench, 6 - s.dim_wrench, &scene))
            .collect();
        Ok(Self {
            scene,
            planned,
            setpoints: task.setpoints().collect(),
            graph,
        })
    }

    /// The default executor settings at `rate_hz`, the robot centred on the path; the
    /// recogniser's candidates are the planned CFs (set `recognition_graph` to
    /// [`Self::graph`] for the whole contact state graph).
    pub fn config(&self, rate_hz: f64) -> ExecutorConfig {
        let mut config = ExecutorConfig {
            rate_hz,
            ..ExecutorConfig::default()
        };
        let poses: Vec<_> = self.setpoints.iter().map(|s| s.pose).collect();
        config.sim.workspace_centre = workspace_centre(&poses);
        config
    }

    /// The whole stream, queued (and ended) on a channel.
    pub fn events(&self) -> mpsc::Receiver<StreamEvent> {
        let (tx, rx) = mpsc::sync_channel(self.setpoints.len() + 1);
        for sp in &self.setpoints {
            tx.send(StreamEvent::Setpoint(Box::new(*sp))).unwrap();
        }
        tx.send(StreamEvent::End).unwrap();
        rx
    }

    /// Executes the whole stream with `config`.
    pub fn run(&self, config: &ExecutorConfig) -> Result<RunSummary, ExecError> {
        run_loop(
            &self.events(),
            &self.scene,
            &self.planned,
            config,
            &mut |_| {},
        )
    }

    /// [`run`](Self::run), replanning `task` in process when `config.replan` says so
    /// ([`InProcessReplanner`]).
    pub fn run_replanning(
        &self,
        task: &TaskSpec,
        config: &ExecutorConfig,
    ) -> Result<RunSummary, ExecError> {
        self.run_with(config, &mut InProcessReplanner::of(task), &mut |_| {})
    }

    /// [`run`](Self::run), replanning through `replanner`, each record handed to `sink`.
    pub fn run_with(
        &self,
        config: &ExecutorConfig,
        replanner: &mut dyn Replanner,
        sink: &mut dyn FnMut(TelemetryRecord),
    ) -> Result<RunSummary, ExecError> {
        run_loop_replanning(
            &mut &self.events(),
            &WallClock,
            &self.scene,
            &self.planned,
            config,
            Some(replanner),
            sink,
        )
    }
}

/// Replans a planning task in process, as the server's replan route does
/// ([`PlanningTask::replanned`], then the pipeline).
pub struct InProcessReplanner {
    /// The task executed.
    pub task: PlanningTask,
}

impl InProcessReplanner {
    /// The replanner of `task` (a planning task).
    pub fn of(task: &TaskSpec) -> Self {
        let TaskSpec::Planning(task) = task else {
            panic!("only a planning task replans")
        };
        Self {
            task: (**task).clone(),
        }
    }
}

impl Replanner for InProcessReplanner {
    fn replan(&mut self, request: &ReplanRequest) -> Result<NewPlan, String> {
        let pose = |p: &cfplan::se3::PoseJson| p.to_pose().map_err(|e| e.to_string());
        let from = ReplanStart {
            cf: request.cf.clone(),
            pose: pose(&request.pose)?,
            fixed_pose: request.fixed_pose.as_ref().map(pose).transpose()?,
        };
        let said = |e: String| {
            eprintln!(
                "replan refused ({:?} at {:?} s): {e}",
                request.reason, request.t
            );
            e
        };
        let (task, label) = self
            .task
            .replanned(&from, &|_| None)
            .map_err(|e| said(e.to_string()))?;
        let stream = PlannedStream::of_spec(&TaskSpec::Planning(Box::new(task))).map_err(said)?;
        eprintln!(
            "replanned from {label} ({:?} at {:?} s): {} CFs",
            request.reason,
            request.t,
            stream.planned.len()
        );
        Ok(NewPlan {
            task_id: format!("in-process {label}"),
            planned: stream.planned.clone(),
            source: Box::new(stream.events()),
        })
    }
}

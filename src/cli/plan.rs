//! `cfplan plan TASK.json`: runs the task generator over an explicit-path task.

use std::path::Path;

use cfplan::task::ExplicitPathTask;

use super::summary;

pub fn run(task_path: &Path, setpoints: Option<&Path>) -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(task_path)
        .map_err(|e| format!("cannot read {}: {e}", task_path.display()))?;
    let task = ExplicitPathTask::from_json(&text)?;
    let ctg = task.generate()?;
    print!("{}", summary::table(&task, &ctg));
    if let Some(out) = setpoints {
        let n = summary::write_ndjson(&ctg, out)?;
        println!("wrote {n} setpoints to {}", out.display());
    }
    Ok(())
}

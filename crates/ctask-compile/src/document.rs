//! A run's report as the plan document (`ctask-plan/1`): the goal becomes a check the
//! validator can evaluate without the `.ctask` file.

use crate::record::{RecordInput, record};
use crate::run::RunReport;
use ctask_core::StopReason;
use ctask_index::cmp::CmpOp;
use ctask_plan::{
    Cause, CompareOp, Comparison, DocGoal, DocStats, Document, Failure, GoalCall, GoalCheck,
};
use ctask_robot::{GeoCond, Scene};
use std::collections::BTreeMap;

/// The goal condition in the document's terms.
pub fn goal_check(c: &GeoCond, scene: &Scene) -> GoalCheck {
    let names = |args: &[ctask_robot::EntityRef]| -> Vec<String> {
        args.iter()
            .map(|e| scene.entity_name(*e).to_string())
            .collect()
    };
    match c {
        GeoCond::True => GoalCheck::True(()),
        GeoCond::False => GoalCheck::False(()),
        GeoCond::Pred { name, args, hand } => {
            let mut args = names(args);
            if let Some(h) = hand {
                args.push(scene.robot.hands()[h.idx()].name.clone());
            }
            GoalCheck::Pred(GoalCall {
                name: name.name().to_string(),
                args,
            })
        }
        GeoCond::Compare {
            measure,
            a,
            b,
            op,
            value,
        } => GoalCheck::Compare(Comparison {
            measure: measure.name().to_string(),
            args: names(&[*a, *b]),
            op: match op {
                CmpOp::Lt => CompareOp::Lt,
                CmpOp::Le => CompareOp::Le,
                CmpOp::Gt => CompareOp::Gt,
                CmpOp::Ge => CompareOp::Ge,
            },
            value: *value,
        }),
        GeoCond::Fact(f) => GoalCheck::Fact(f.clone()),
        GeoCond::Extern { name, args } => GoalCheck::Extern(GoalCall {
            name: name.clone(),
            args: names(args),
        }),
        GeoCond::Not(c) => GoalCheck::Not(Box::new(goal_check(c, scene))),
        GeoCond::And(cs) => GoalCheck::And(cs.iter().map(|c| goal_check(c, scene)).collect()),
        GeoCond::Or(cs) => GoalCheck::Or(cs.iter().map(|c| goal_check(c, scene)).collect()),
    }
}

/// Why an unsolved search stopped, in words.
pub fn stop_text(r: StopReason) -> &'static str {
    match r {
        StopReason::Iterations => "the iteration budget ran out",
        StopReason::Time => "the time budget ran out",
        StopReason::Cancelled => "the run was interrupted",
        StopReason::NoWork => "no action had anything left to try",
    }
}

/// The plan document of a run. `with_tree` adds the trajectory graph's edges.
pub fn document(
    report: &RunReport,
    source: &str,
    task: &str,
    seed: u64,
    with_tree: bool,
    with_times: bool,
) -> Document {
    let scene = &report.world.scene;
    let counter = |k: &str| report.stats.counters.get(k).copied().unwrap_or(0);
    let mut time_s = BTreeMap::new();
    for (k, v) in &report.stats.time {
        time_s.insert(k.to_string(), v.as_secs_f64());
    }
    let stats = DocStats {
        iterations: report.stats.iterations,
        states: report.states as u64,
        motion_calls: counter("motion_calls"),
        collision_checks: counter("collision_checks"),
        symbolic_plans: counter("symbolic_plans"),
        planning_s: if with_times {
            report.elapsed.as_secs_f64()
        } else {
            0.0
        },
        resolution: scene.max_step,
        time_s: with_times.then_some(time_s),
    };
    let goal = DocGoal {
        satisfied: report.goal_satisfied,
        expr: report.goal.as_ref().map_or_else(
            || "the task's action completes".to_string(),
            |g| g.describe(scene),
        ),
        check: report.goal.as_ref().map(|g| goal_check(g, scene)),
    };
    let failure = report.stopped.map(|r| {
        let (action, attempts, failures, causes) = match &report.failing {
            Some(f) => (
                f.action.clone(),
                f.stats.attempts,
                f.stats.attempts - f.stats.successes,
                f.reasons
                    .iter()
                    .map(|(reason, count)| Cause {
                        reason: reason.clone(),
                        count: *count,
                    })
                    .collect(),
            ),
            None => (task.to_string(), 0, 0, Vec::new()),
        };
        Failure {
            action,
            attempts,
            failures,
            reason: stop_text(r).to_string(),
            causes,
        }
    });
    let tree = with_tree.then(|| {
        serde_json::Value::Array(
            report
                .tree
                .iter()
                .map(|(a, b, action, solved)| {
                    serde_json::json!({"from": a, "to": b, "action": action, "solved": solved})
                })
                .collect(),
        )
    });
    record(RecordInput {
        source,
        task,
        seed,
        solved: report.solved,
        scene,
        start: &report.world.start,
        segments: &report.segments,
        final_state: &report.final_state,
        stats,
        goal,
        failure,
        tree,
        execution: report.execution.as_ref(),
        robot_source: report.world.robot_source.as_ref(),
    })
}

//! The results of a set of trials: the JSON and CSV records, the summary, and
//! the table printed in the layout of the paper's Table I.
//!
//! Everything in a [`TrialRecord`] except the plan times is a function of the
//! scenario and the seed: the same seed gives the same table. Timings are
//! kept apart (plan seconds per iteration, wall time) and printed below the
//! table.

use serde::{Deserialize, Serialize};

/// An error between the estimated and the true object pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseError {
    /// Distance between the estimated and true object centres (m).
    pub linear_m: f64,
    /// `1 - |<q_est, q_true>|` of the unit quaternions.
    pub angular: f64,
}

/// The single open-loop attempt.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SingleRecord {
    /// A force-closure grasp above the scenario's threshold, with no
    /// unexpected contact on the approach.
    pub success: bool,
    /// Ferrari-Canny epsilon of the final grasp (0 when none was reached).
    pub quality: f64,
    /// Plan time of the attempt (s).
    pub plan_secs: Vec<f64>,
    /// Why the attempt ended.
    pub outcome: String,
}

/// A re-planning strategy (ReGrasp or ReGrasp+IG).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrategyRecord {
    /// Ended with a force-closure grasp above the threshold.
    pub success: bool,
    /// Planning iterations used (attempts, including the successful one).
    pub iterations: usize,
    /// Ferrari-Canny epsilon of the final grasp (0 when none was reached).
    pub quality: f64,
    /// Plan time of every iteration (s).
    pub plan_secs: Vec<f64>,
    /// What each iteration ended in, in order.
    pub iteration_outcomes: Vec<String>,
    /// The error of the goal hypothesis p1 each iteration planned for,
    /// against the truth (scoring only: the robot never sees it).
    pub iteration_errors: Vec<PoseError>,
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrialRecord {
    /// 1-based trial number, as in the scenario's `[[trials]]`.
    pub index: usize,
    /// The error of the initial estimate (the belief's most likely pose) as
    /// measured against the truth.
    pub initial_error: PoseError,
    /// The error the trial asked the camera calibration to inject.
    pub injected_error: PoseError,
    /// The single attempt.
    pub single: SingleRecord,
    /// Re-planning with the plain cost.
    pub regrasp: StrategyRecord,
    /// Re-planning with the information-gain cost.
    pub regrasp_ig: StrategyRecord,
}

/// Aggregates of one strategy over the trials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrategySummary {
    /// Trials that succeeded.
    pub successes: usize,
    /// Trials run.
    pub trials: usize,
    /// Mean iterations over all trials.
    pub mean_iterations: f64,
    /// Mean quality over the successful trials (0 when none).
    pub mean_quality: f64,
    /// `mean_quality / nominal_quality`.
    pub quality_ratio_to_nominal: f64,
    /// Median plan time over every plan of the strategy (s).
    pub median_plan_secs: f64,
}

/// The summary below the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// Quality of the nominal grasp (the grasp closed at the true pose).
    pub nominal_quality: f64,
    /// The single attempt.
    pub single: StrategySummary,
    /// ReGrasp.
    pub regrasp: StrategySummary,
    /// ReGrasp+IG.
    pub regrasp_ig: StrategySummary,
    /// `median plan time of ReGrasp+IG / median plan time of ReGrasp`.
    pub ig_plain_plan_time_ratio: f64,
    /// Wall time of the whole run (s).
    pub wall_secs: f64,
}

/// Everything `palpate trials --out` writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrialsReport {
    /// The scenario file the trials came from.
    pub scenario: String,
    /// The master seed.
    pub seed: u64,
    /// One record per trial, in trial order.
    pub trials: Vec<TrialRecord>,
    /// Aggregates.
    pub summary: Summary,
}

fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f64::total_cmp);
    let mid = values.len() / 2;
    if values.len() % 2 == 1 {
        values[mid]
    } else {
        0.5 * (values[mid - 1] + values[mid])
    }
}

fn summarise(
    rows: impl Iterator<Item = (bool, usize, f64, Vec<f64>)>,
    nominal_quality: f64,
) -> StrategySummary {
    let (mut successes, mut trials, mut iterations, mut quality_sum) = (0, 0, 0usize, 0.0);
    let mut plan_secs = Vec::new();
    for (success, iters, quality, plans) in rows {
        trials += 1;
        iterations += iters;
        if success {
            successes += 1;
            quality_sum += quality;
        }
        plan_secs.extend(plans);
    }
    let mean_quality = if successes > 0 {
        quality_sum / successes as f64
    } else {
        0.0
    };
    StrategySummary {
        successes,
        trials,
        mean_iterations: if trials > 0 {
            iterations as f64 / trials as f64
        } else {
            0.0
        },
        mean_quality,
        quality_ratio_to_nominal: if nominal_quality > 0.0 {
            mean_quality / nominal_quality
        } else {
            0.0
        },
        median_plan_secs: median(&mut plan_secs),
    }
}

impl Summary {
    /// Aggregates the trial records.
    #[must_use]
    pub fn from_trials(trials: &[TrialRecord], nominal_quality: f64, wall_secs: f64) -> Self {
        let single = summarise(
            trials.iter().map(|t| {
                (
                    t.single.success,
                    1,
                    t.single.quality,
                    t.single.plan_secs.clone(),
                )
            }),
            nominal_quality,
        );
        let strategy = |pick: fn(&TrialRecord) -> &StrategyRecord| {
            summarise(
                trials
                    .iter()
                    .map(pick)
                    .map(|s| (s.success, s.iterations, s.quality, s.plan_secs.clone())),
                nominal_quality,
            )
        };
        let regrasp = strategy(|t| &t.regrasp);
        let regrasp_ig = strategy(|t| &t.regrasp_ig);
        let ig_plain_plan_time_ratio = if regrasp.median_plan_secs > 0.0 {
            regrasp_ig.median_plan_secs / regrasp.median_plan_secs
        } else {
            0.0
        };
        Self {
            nominal_quality,
            single,
            regrasp,
            regrasp_ig,
            ig_plain_plan_time_ratio,
            wall_secs,
        }
    }
}

fn success_word(success: bool) -> &'static str {
    if success { "success" } else { "failure" }
}

fn iterations_cell(s: &StrategyRecord) -> String {
    if s.success {
        s.iterations.to_string()
    } else {
        format!("{} (fail)", s.iterations)
    }
}

impl TrialsReport {
    /// The table in the layout of the paper's Table I, then the summary.
    #[must_use]
    pub fn to_table(&self) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{:>3}  {:>10} {:>10}  {:>8}  {:>10} {:>9}  {:>10} {:>9}",
            "#", "linear(m)", "angular", "single", "ReGrasp it", "FCA", "ReG+IG it", "FCA"
        );
        for t in &self.trials {
            let _ = writeln!(
                out,
                "{:>3}  {:>10.6} {:>10.6}  {:>8}  {:>10} {:>9.6}  {:>10} {:>9.6}",
                t.index,
                t.initial_error.linear_m,
                t.initial_error.angular,
                success_word(t.single.success),
                iterations_cell(&t.regrasp),
                t.regrasp.quality,
                iterations_cell(&t.regrasp_ig),
                t.regrasp_ig.quality,
            );
        }
        let s = &self.summary;
        let _ = writeln!(out);
        let _ = writeln!(
            out,
            "nominal grasp quality (true pose): {:.6}",
            s.nominal_quality
        );
        for (name, x) in [
            ("single", &s.single),
            ("ReGrasp", &s.regrasp),
            ("ReGrasp+IG", &s.regrasp_ig),
        ] {
            let _ = writeln!(
                out,
                "{name:<11} success {}/{}  mean iterations {:.2}  mean quality {:.6} ({:.2} x nominal)",
                x.successes,
                x.trials,
                x.mean_iterations,
                x.mean_quality,
                x.quality_ratio_to_nominal
            );
        }
        let _ = writeln!(out);
        let _ = writeln!(
            out,
            "timing: median plan ReGrasp {:.3} s, ReGrasp+IG {:.3} s, IG/plain {:.2}; wall {:.1} s",
            s.regrasp.median_plan_secs,
            s.regrasp_ig.median_plan_secs,
            s.ig_plain_plan_time_ratio,
            s.wall_secs
        );
        out
    }

    /// One CSV line per trial, with a header.
    #[must_use]
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        let mut out = String::from(
            "index,linear_m,angular,injected_linear_m,injected_angular,single_success,single_quality,\
             regrasp_success,regrasp_iterations,regrasp_quality,regrasp_ig_success,regrasp_ig_iterations,regrasp_ig_quality\n",
        );
        for t in &self.trials {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{},{},{},{},{},{},{}",
                t.index,
                t.initial_error.linear_m,
                t.initial_error.angular,
                t.injected_error.linear_m,
                t.injected_error.angular,
                t.single.success,
                t.single.quality,
                t.regrasp.success,
                t.regrasp.iterations,
                t.regrasp.quality,
                t.regrasp_ig.success,
                t.regrasp_ig.iterations,
                t.regrasp_ig.quality,
            );
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strategy(success: bool, iterations: usize, quality: f64) -> StrategyRecord {
        StrategyRecord {
            success,
            iterations,
            quality,
            plan_secs: vec![0.1; iterations],
            iteration_outcomes: vec!["contact".into(); iterations],
            iteration_errors: vec![
                PoseError {
                    linear_m: 0.01,
                    angular: 0.001
                };
                iterations
            ],
        }
    }

    pub(crate) fn sample_report() -> TrialsReport {
        let trials = vec![
            TrialRecord {
                index: 1,
                initial_error: PoseError {
                    linear_m: 0.05,
                    angular: 0.006,
                },
                injected_error: PoseError {
                    linear_m: 0.055,
                    angular: 0.0063,
                },
                single: SingleRecord {
                    success: true,
                    quality: 0.006,
                    plan_secs: vec![0.1],
                    outcome: "force closure".into(),
                },
                regrasp: strategy(true, 1, 0.006),
                regrasp_ig: strategy(true, 2, 0.005),
            },
            TrialRecord {
                index: 2,
                initial_error: PoseError {
                    linear_m: 0.06,
                    angular: 0.05,
                },
                injected_error: PoseError {
                    linear_m: 0.06,
                    angular: 0.055,
                },
                single: SingleRecord {
                    success: false,
                    quality: 0.0,
                    plan_secs: vec![0.1],
                    outcome: "contact on approach".into(),
                },
                regrasp: strategy(false, 10, 0.0),
                regrasp_ig: strategy(true, 1, 0.007),
            },
        ];
        let summary = Summary::from_trials(&trials, 0.007, 12.5);
        TrialsReport {
            scenario: "s.toml".into(),
            seed: 1,
            trials,
            summary,
        }
    }

    #[test]
    fn summary_counts_successes_and_iterations() {
        let r = sample_report();
        assert_eq!(r.summary.single.successes, 1);
        assert_eq!(r.summary.regrasp.successes, 1);
        assert!((r.summary.regrasp.mean_iterations - 5.5).abs() < 1e-12);
        assert!((r.summary.regrasp_ig.mean_quality - 0.006).abs() < 1e-12);
        assert!((r.summary.regrasp_ig.quality_ratio_to_nominal - 0.006 / 0.007).abs() < 1e-12);
    }

    #[test]
    fn json_round_trips() {
        let r = sample_report();
        let json = serde_json::to_string_pretty(&r).unwrap();
        let back: TrialsReport = serde_json::from_str(&json).unwrap();
        assert_eq!(back, r);
    }

    #[test]
    fn table_has_a_row_per_trial_and_csv_a_line_per_trial() {
        let r = sample_report();
        let table = r.to_table();
        assert!(table.contains("10 (fail)"));
        assert_eq!(r.to_csv().lines().count(), 3);
    }

    #[test]
    fn median_of_even_and_odd() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
        assert_eq!(median(&mut []), 0.0);
    }
}

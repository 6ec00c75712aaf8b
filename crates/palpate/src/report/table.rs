//! The report as text: one row per trial in the layout of the paper's
//! Table I (single attempt, then iterations and quality per re-planning
//! strategy), then the summary with its intervals and paired tests.

use std::fmt::Write;

use super::summary::Summary;
use super::{TrialsReport, variant_name};
use crate::records::strategy_names::{self, SINGLE};
use crate::records::{Setup, StrategyRecord, TrialRecord};

/// The name in the paper's Table I of a strategy's report name (the name
/// itself for one this build does not know, as in a merged report).
fn label(name: &str) -> &str {
    strategy_names::label(name)
}

fn iterations_cell(s: &StrategyRecord) -> String {
    match (s.success, s.end) {
        (true, _) => s.iteration_count().to_string(),
        (false, super::StrategyEnd::Failed) => format!("{} (error)", s.iteration_count()),
        (false, _) => format!("{} (fail)", s.iteration_count()),
    }
}

fn row(out: &mut String, t: &TrialRecord, strategies: &[String]) {
    let _ = write!(out, "{:>4}", t.index);
    match &t.setup {
        Setup::Failed(f) => {
            let _ = write!(
                out,
                "  {:>10.6} {:>10.6}  setup failed ({}): {}",
                t.injected_error.linear_m,
                t.injected_error.angular,
                variant_name(&f.step),
                f.detail
            );
        }
        Setup::Fitted { initial_error, .. } => {
            let _ = write!(
                out,
                "  {:>10.6} {:>10.6}",
                initial_error.linear_m, initial_error.angular
            );
            for name in strategies {
                let Some(s) = t.strategy(name) else { continue };
                // The single attempt has one iteration: its column says
                // how it ended.
                if name == SINGLE {
                    let word = if s.success { "success" } else { "failure" };
                    let _ = write!(out, "  {word:>8}");
                } else {
                    let _ = write!(out, "  {:>10} {:>9.6}", iterations_cell(s), s.quality);
                }
            }
        }
    }
    let _ = writeln!(out);
}

fn header(out: &mut String, strategies: &[String]) {
    let _ = write!(out, "{:>4}  {:>10} {:>10}", "#", "linear(m)", "angular");
    for name in strategies {
        if name == SINGLE {
            let _ = write!(out, "  {:>8}", label(name));
        } else {
            let _ = write!(out, "  {:>10} {:>9}", format!("{} it", short(name)), "FCA");
        }
    }
    let _ = writeln!(out);
}

/// The column heading of a strategy in the per-trial table.
fn short(name: &str) -> &str {
    strategy_names::short_label(name)
}

fn percent(x: f64) -> String {
    format!("{:.1}", 100.0 * x)
}

fn summary_lines(out: &mut String, s: &Summary) {
    let n = &s.nominal_quality;
    let _ = writeln!(
        out,
        "nominal grasp quality (true pose, {} planner seeds): {:.6} (sd {:.6}, min {:.6}, max {:.6})",
        n.runs.len(),
        n.mean,
        n.std_dev,
        n.min,
        n.max
    );
    let failed: usize = s.setup_failures.values().sum();
    let _ = write!(out, "trials {}, setup failures {failed}", s.trials);
    for (step, count) in &s.setup_failures {
        let _ = write!(out, " ({step}: {count})");
    }
    let _ = writeln!(out);
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "{:<14} {:>9} {:>15}  {:>22}  {:>22}  {:>9}  ends",
        "strategy",
        "success",
        "95% Wilson (%)",
        "iterations (succ.) 95%",
        "iterations (all) 95%",
        "quality"
    );
    for x in &s.strategies {
        let ci = |m: &palpate_stats::mean::MeanEstimate| {
            format!("{:.2} [{:.2}, {:.2}]", m.mean, m.lo, m.hi)
        };
        let ends: Vec<String> = x.ends.iter().map(|(k, v)| format!("{k} {v}")).collect();
        let _ = writeln!(
            out,
            "{:<14} {:>9} {:>15}  {:>22}  {:>22}  {:>9.6}  {}",
            label(&x.strategy),
            format!("{}/{}", x.successes, x.runs),
            format!(
                "{}-{}",
                percent(x.success_interval.lo),
                percent(x.success_interval.hi)
            ),
            ci(&x.iterations_successful),
            ci(&x.iterations_all),
            x.quality.mean,
            ends.join(", ")
        );
    }
    if !s.comparisons.is_empty() {
        let _ = writeln!(out);
        let _ = writeln!(
            out,
            "paired, b vs a               McNemar (a only/b only, p)  both ok  iterations b-a [95% bootstrap]  Wilcoxon p  sign p (+/-/0)"
        );
    }
    for c in &s.comparisons {
        let p = &c.paired;
        let _ = write!(
            out,
            "{:<28} {:>5}/{:<5} p {:<13.4}  {:>7}",
            format!("{} vs {}", label(&c.b), label(&c.a)),
            p.outcomes.only_a,
            p.outcomes.only_b,
            p.mcnemar_p,
            p.outcomes.both,
        );
        if let Some(it) = &p.iterations {
            let _ = write!(
                out,
                "  {:>+6.3} [{:+.3}, {:+.3}]          {:<10.4}  {:.4} ({}/{}/{})",
                it.mean_difference,
                it.bootstrap.lo,
                it.bootstrap.hi,
                it.wilcoxon.p_value,
                it.sign.p_value,
                it.sign.positive,
                it.sign.negative,
                it.sign.zeros,
            );
        }
        let _ = writeln!(out);
    }
    let bins = &s.success_by_initial_error;
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "{} success by initial linear error:",
        label(&bins.strategy)
    );
    for b in bins.bins.iter().filter(|b| b.trials > 0) {
        let _ = writeln!(
            out,
            "  {:.2}-{:.2} m  {:>4}/{:<4} 95% {}-{}%",
            b.lo,
            b.hi,
            b.successes,
            b.trials,
            percent(b.interval.lo),
            percent(b.interval.hi)
        );
    }
}

impl TrialsReport {
    /// The table in the layout of the paper's Table I, then the summary and
    /// the timing line.
    #[must_use]
    pub fn to_table(&self) -> String {
        let mut out = String::new();
        header(&mut out, &self.strategies);
        for t in &self.trials {
            row(&mut out, t, &self.strategies);
        }
        let _ = writeln!(out);
        if !self.complete {
            let _ = writeln!(
                out,
                "INCOMPLETE: {} of {} trials finished (resume with --resume)",
                self.trials.len(),
                self.expected_trials()
            );
        }
        summary_lines(&mut out, &self.summary);
        let t = &self.timing;
        let _ = writeln!(out);
        // The single attempt's one plan is ReGrasp's first.
        let plans: Vec<String> = self
            .strategies
            .iter()
            .filter(|s| s.as_str() != SINGLE)
            .filter_map(|s| {
                t.median_plan_secs
                    .get(s)
                    .map(|v| format!("{} {v:.3} s", label(s)))
            })
            .collect();
        let _ = writeln!(
            out,
            "timing: median plan {}; wall {:.1} s",
            plans.join(", "),
            t.wall_secs
        );
        let phases = t.phase_secs.named();
        let total: f64 = phases.iter().map(|(_, secs)| secs).sum();
        if total > 0.0 {
            let shares: Vec<String> = phases
                .iter()
                .map(|(name, secs)| format!("{name} {secs:.1} s ({:.0}%)", 100.0 * secs / total))
                .collect();
            let _ = writeln!(
                out,
                "time by phase (summed over trials): {}; {:.1} trials/min",
                shares.join(", "),
                60.0 * self.trials.len() as f64 / t.wall_secs.max(f64::MIN_POSITIVE)
            );
        }
        let fast_forwarded: Vec<f64> = self
            .trials
            .iter()
            .flat_map(|t| &t.strategies)
            .filter_map(|s| s.fast_forwarded_share)
            .collect();
        if !fast_forwarded.is_empty() {
            let _ = writeln!(
                out,
                "free-space fast-forward: {:.0}% of the control steps on average over {} strategy runs",
                100.0 * fast_forwarded.iter().sum::<f64>() / fast_forwarded.len() as f64,
                fast_forwarded.len()
            );
        }
        out
    }

    /// Trials this report should hold when complete (its shard of the
    /// selection, or the whole selection).
    #[must_use]
    pub fn expected_trials(&self) -> usize {
        match self.shard {
            Some(shard) => crate::records::shard_of(&self.selection, shard).len(),
            None => self.selection.len(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::header;

    #[test]
    fn only_the_single_attempt_gets_the_outcome_column() {
        let names = |v: &[&str]| v.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
        let mut with_single = String::new();
        header(&mut with_single, &names(&["single", "regrasp"]));
        assert!(
            with_single.contains("    single  ReGrasp it       FCA"),
            "{with_single}"
        );
        let mut without = String::new();
        header(&mut without, &names(&["regrasp", "regrasp-tr"]));
        assert!(
            without.contains("  ReGrasp it       FCA   ReG+TR it       FCA"),
            "{without}"
        );
    }
}

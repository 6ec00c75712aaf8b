//! `palpate compare A.json B.json [--strategy NAME]... [--pair A_NAME:B_NAME]...`:
//! the same trials run under two conditions (two reports of one study, say
//! without and with sensing faults, or a glued and a free object), paired
//! trial by trial. `--pair` compares one strategy of A with another of B
//! (ReGrasp under the paper's observation model against a strategy under
//! another, say).
//!
//! For each strategy both reports ran: success in each with its Wilson
//! interval, McNemar's exact test on the discordant trials, and the paired
//! difference of iterations (B - A) on the trials both solved with its
//! bootstrap interval and Wilcoxon signed-rank p. Then, for each report,
//! what only the testbed knew: the sensing faults injected, the object's
//! motion, and the belief's health (updates, collapses, the smallest ESS,
//! any non-finite one); how often the object was tracked; and what the
//! updates after a fault did to the belief mass near the truth.
//!
//! Then the equivalence of the two conditions per strategy, as a change
//! that should not alter outcomes (a speed-up, a smaller belief) is judged
//! (docs/statistics.md, "Equivalence"): McNemar's p above 0.05 on success
//! and TOST on the paired iterations (every paired trial, B - A) within
//! `+-margin` (`--equivalence`, default 0.15) at alpha 0.05.
//!
//! Both reports must have the same master seed, and trials are paired by
//! number, each with the same trial seed and injected error: two reports of
//! different studies are refused.

use std::fmt::Write as _;
use std::path::PathBuf;

use palpate_geometry::rng::derive_seed;
use palpate_stats::equivalence::tost_paired;
use palpate_stats::paired::{PairedComparison, mcnemar_exact};
use palpate_stats::proportion::wilson_interval;

use crate::merge::load;
use crate::{CliError, Outcome};
use palpate::records::Tracking;
use palpate::report::summary::{BOOTSTRAP_RESAMPLES, CONFIDENCE};
use palpate::report::{Setup, StrategyRecord, TrialRecord, TrialsReport};

/// The command's arguments.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct CompareArgs {
    /// The baseline report (`palpate trials --out`): differences are B - A.
    pub a: PathBuf,
    /// The other report, of the same study.
    pub b: PathBuf,
    /// Compare only this strategy (repeatable; default every strategy both
    /// reports ran).
    #[arg(long = "strategy", value_name = "NAME")]
    pub strategies: Vec<String>,
    /// Compare strategy `A_NAME` of A with strategy `B_NAME` of B
    /// (repeatable; after the `--strategy` ones).
    #[arg(long = "pair", value_name = "A_NAME:B_NAME")]
    pub pairs: Vec<String>,
    /// The equivalence margin on paired iterations (B - A): equivalent
    /// when TOST holds within +-MARGIN at alpha 0.05 and McNemar's p on
    /// success is above 0.05.
    #[arg(long = "equivalence", value_name = "MARGIN", default_value_t = EQUIVALENCE_MARGIN)]
    pub equivalence_margin: f64,
}

/// The default equivalence margin on paired iterations.
pub const EQUIVALENCE_MARGIN: f64 = 0.15;
/// The level of each one-sided test, and McNemar's threshold.
pub const EQUIVALENCE_ALPHA: f64 = 0.05;

/// Seed of the bootstrap (fixed: the same reports give the same text).
const BOOTSTRAP_SEED: u64 = 0xC0FFEE;

/// Reads both reports and prints the comparison.
///
/// # Errors
/// [`CliError`] naming the file that cannot be read or does not pair.
pub fn run(args: &CompareArgs) -> Result<(String, Outcome), CliError> {
    let a = load(&args.a)?;
    let b = load(&args.b)?;
    if !(args.equivalence_margin.is_finite() && args.equivalence_margin > 0.0) {
        return Err(CliError::BadInput(format!(
            "--equivalence {}: the margin must be finite and > 0",
            args.equivalence_margin
        )));
    }
    let pairs = pair_trials(&a, &b, args)?;
    let strategies = compared_strategies(&a, &b, args)?;
    let mut out = String::new();
    let _ = writeln!(out, "A = {}", args.a.display());
    let _ = writeln!(out, "B = {}", args.b.display());
    let _ = writeln!(out, "trials paired: {}", pairs.len());
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "{:<14} {:>9} {:>12}  {:>9} {:>12}  {:>22}  {:>7}  {:>30}  {:>10}",
        "strategy",
        "A success",
        "95% (%)",
        "B success",
        "95% (%)",
        "McNemar A only/B only p",
        "both ok",
        "iterations B-A [95% bootstrap]",
        "Wilcoxon p"
    );
    for (k, names) in strategies.iter().enumerate() {
        compare_strategy(
            &mut out,
            names,
            &pairs,
            derive_seed(BOOTSTRAP_SEED, k as u64),
        );
    }
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "equivalence (McNemar p > {EQUIVALENCE_ALPHA} on success, TOST on paired iterations B-A \
         within +-{} at alpha {EQUIVALENCE_ALPHA}):",
        args.equivalence_margin
    );
    for names in &strategies {
        equivalence_line(&mut out, names, &pairs, args.equivalence_margin);
    }
    for (label, second) in [("A", false), ("B", true)] {
        let _ = writeln!(out);
        let _ = writeln!(out, "{label}: what the testbed knew, on the paired trials");
        for (name_a, name_b) in &strategies {
            let name = if second { name_b } else { name_a };
            let runs: Vec<(&TrialRecord, &StrategyRecord)> = pairs
                .iter()
                .map(|&(ta, tb)| if second { tb } else { ta })
                .filter_map(|t| Some((t, t.strategy(name)?)))
                .collect();
            let _ = writeln!(out, "  {name}: {}", ground_truth_line(&runs));
            if let Some(line) = fault_updates_line(&runs) {
                let _ = writeln!(out, "  {name}: {line}");
            }
        }
    }
    Ok((out, Outcome::Ok))
}

/// The strategies compared, as `(name in A, name in B)`: the `--strategy`
/// ones, then the `--pair` ones; without either, every strategy both
/// reports ran.
fn compared_strategies(
    a: &TrialsReport,
    b: &TrialsReport,
    args: &CompareArgs,
) -> Result<Vec<(String, String)>, CliError> {
    let mut compared: Vec<(String, String, &str)> = args
        .strategies
        .iter()
        .map(|s| (s.clone(), s.clone(), "--strategy"))
        .collect();
    for pair in &args.pairs {
        let Some((name_a, name_b)) = pair.split_once(':') else {
            return Err(CliError::BadInput(format!(
                "--pair {pair}: expected A_NAME:B_NAME"
            )));
        };
        compared.push((name_a.to_owned(), name_b.to_owned(), "--pair"));
    }
    if compared.is_empty() {
        return Ok(a
            .strategies
            .iter()
            .filter(|s| b.strategies.contains(s))
            .map(|s| (s.clone(), s.clone()))
            .collect());
    }
    for (name_a, name_b, flag) in &compared {
        for (name, report, path) in [(name_a, a, &args.a), (name_b, b, &args.b)] {
            if !report.strategies.contains(name) {
                return Err(CliError::BadInput(format!(
                    "{flag} {name}: not in {} (it has {})",
                    path.display(),
                    report.strategies.join(", ")
                )));
            }
        }
    }
    Ok(compared.into_iter().map(|(a, b, _)| (a, b)).collect())
}

/// The trials of both reports, matched by number; both must hold the same
/// trials (number, seed, injected error).
fn pair_trials<'r>(
    a: &'r TrialsReport,
    b: &'r TrialsReport,
    args: &CompareArgs,
) -> Result<Vec<(&'r TrialRecord, &'r TrialRecord)>, CliError> {
    if a.seed != b.seed {
        return Err(CliError::BadInput(format!(
            "{}: master seed {} is not the {} of {}: the reports are of different studies",
            args.b.display(),
            b.seed,
            a.seed,
            args.a.display()
        )));
    }
    let mut pairs = Vec::new();
    for ta in &a.trials {
        let Some(tb) = b.trials.iter().find(|t| t.index == ta.index) else {
            continue;
        };
        if tb.seed != ta.seed || tb.injected_error != ta.injected_error {
            return Err(CliError::BadInput(format!(
                "{}: trial {} is not the trial {} ran (seed {} against {}): the reports are of \
                 different studies",
                args.b.display(),
                ta.index,
                args.a.display(),
                tb.seed,
                ta.seed
            )));
        }
        pairs.push((ta, tb));
    }
    if pairs.is_empty() {
        return Err(CliError::BadInput(format!(
            "{} and {}: no trial in common",
            args.a.display(),
            args.b.display()
        )));
    }
    Ok(pairs)
}

fn percent_range(successes: usize, runs: usize) -> String {
    let ci = wilson_interval(successes as u64, runs as u64, CONFIDENCE);
    format!("{:.1}-{:.1}", 100.0 * ci.lo, 100.0 * ci.hi)
}

/// The runs of strategy `name_a` in A and `name_b` in B, paired over the
/// trials where it ran in both.
fn strategy_runs<'r>(
    (name_a, name_b): &(String, String),
    pairs: &[(&'r TrialRecord, &'r TrialRecord)],
) -> Vec<(&'r StrategyRecord, &'r StrategyRecord)> {
    pairs
        .iter()
        .filter_map(|(ta, tb)| Some((ta.strategy(name_a)?, tb.strategy(name_b)?)))
        .collect()
}

/// How a compared pair is named: the strategy, or `A_NAME:B_NAME`.
fn pair_label((name_a, name_b): &(String, String)) -> String {
    if name_a == name_b {
        name_a.clone()
    } else {
        format!("{name_a}:{name_b}")
    }
}

/// One line: the strategy under A and B, paired over the trials where it
/// ran in both.
fn compare_strategy(
    out: &mut String,
    names: &(String, String),
    pairs: &[(&TrialRecord, &TrialRecord)],
    seed: u64,
) {
    let runs = strategy_runs(names, pairs);
    let name = pair_label(names);
    let column = |second: bool| -> (Vec<bool>, Vec<f64>) {
        runs.iter()
            .map(|&(a, b)| {
                let s = if second { b } else { a };
                (s.success, s.iteration_count() as f64)
            })
            .unzip()
    };
    let (a_success, a_iterations) = column(false);
    let (b_success, b_iterations) = column(true);
    let count = |v: &[bool]| v.iter().filter(|s| **s).count();
    let (na, nb, n) = (count(&a_success), count(&b_success), runs.len());
    let _ = write!(
        out,
        "{:<14} {:>9} {:>12}  {:>9} {:>12}",
        name,
        format!("{na}/{n}"),
        percent_range(na, n),
        format!("{nb}/{n}"),
        percent_range(nb, n),
    );
    match PairedComparison::new(
        &a_success,
        &b_success,
        &a_iterations,
        &b_iterations,
        BOOTSTRAP_RESAMPLES,
        seed,
    ) {
        Ok(p) => {
            let _ = write!(
                out,
                "  {:>5}/{:<5} p {:<8.4}  {:>7}",
                p.outcomes.only_a, p.outcomes.only_b, p.mcnemar_p, p.outcomes.both
            );
            if let Some(it) = &p.iterations {
                let _ = write!(
                    out,
                    "  {:>+8.3} [{:+.3}, {:+.3}]        {:<10.4}",
                    it.mean_difference, it.bootstrap.lo, it.bootstrap.hi, it.wilcoxon.p_value
                );
            }
        }
        Err(e) => {
            let _ = write!(out, "  (no paired test: {e})");
        }
    }
    let _ = writeln!(out);
}

/// One strategy's equivalence under A and B over every paired trial where
/// it ran in both: success by McNemar, iterations by TOST.
fn equivalence_line(
    out: &mut String,
    names: &(String, String),
    pairs: &[(&TrialRecord, &TrialRecord)],
    margin: f64,
) {
    let runs = strategy_runs(names, pairs);
    let only_a = runs.iter().filter(|(a, b)| a.success && !b.success).count();
    let only_b = runs.iter().filter(|(a, b)| !a.success && b.success).count();
    let mcnemar = mcnemar_exact(only_a as u64, only_b as u64);
    let differences: Vec<f64> = runs
        .iter()
        .map(|(a, b)| b.iteration_count() as f64 - a.iteration_count() as f64)
        .collect();
    let name = pair_label(names);
    match tost_paired(&differences, margin, EQUIVALENCE_ALPHA) {
        Ok(t) => {
            let equivalent = t.equivalent && mcnemar > EQUIVALENCE_ALPHA;
            let _ = writeln!(
                out,
                "  {name:<14} n {:>4}  McNemar p {mcnemar:<7.4}  iterations B-A {:+.3}, \
                 {:.0}% [{:+.3}, {:+.3}], TOST p {:<9.3e} -> {}",
                t.n,
                t.mean_difference,
                100.0 * (1.0 - 2.0 * EQUIVALENCE_ALPHA),
                t.lo,
                t.hi,
                t.p_value,
                if equivalent {
                    "equivalent"
                } else {
                    "not shown equivalent"
                }
            );
        }
        Err(e) => {
            let _ = writeln!(out, "  {name:<14} (no equivalence test: {e})");
        }
    }
}

/// Faults, object motion and belief health over one strategy's runs.
fn ground_truth_line(runs: &[(&TrialRecord, &StrategyRecord)]) -> String {
    let iterations = runs.iter().flat_map(|(_, r)| &r.iterations);
    let (mut executions, mut false_contacts, mut missed) = (0, 0, 0);
    let (mut updates, mut collapsed, mut non_finite) = (0, 0, 0);
    let mut min_ess = f64::INFINITY;
    let mut moved: Vec<f64> = Vec::new();
    let mut turned: Vec<f64> = Vec::new();
    let (mut seen, mut applied, mut lost) = (0, 0, 0);
    for it in iterations {
        match &it.tracking {
            Some(Tracking::Seen(motion)) => {
                seen += 1;
                applied += usize::from(motion.applied);
            }
            Some(Tracking::Lost { .. }) => lost += 1,
            None => {}
        }
        executions += usize::from(it.plan.is_some());
        false_contacts += usize::from(it.scoring.false_contact);
        missed += it.scoring.missed_chains.len();
        if let Some(u) = &it.update {
            updates += 1;
            collapsed += usize::from(u.collapsed);
            if u.ess_before.is_finite() && u.ess_after.is_finite() {
                min_ess = min_ess.min(u.ess_before);
            } else {
                non_finite += 1;
            }
        }
        if let Some(d) = &it.scoring.object_displacement {
            moved.push(d.linear_m);
            turned.push(d.angular);
        }
    }
    // The displacement at each run's end: how far the object finally was
    // from where it stood.
    let final_moves: Vec<f64> = runs
        .iter()
        .filter_map(|(_, r)| r.iterations.last()?.scoring.object_displacement)
        .map(|d| d.linear_m)
        .collect();
    let mut line = format!(
        "executions {executions}, false contacts {false_contacts}, missed touches {missed}; \
         updates {updates}, collapsed {collapsed}, smallest ESS before resampling {}, \
         non-finite ESS {non_finite}",
        if updates > non_finite {
            format!("{min_ess:.1}")
        } else {
            "-".into()
        }
    );
    if seen + lost > 0 {
        let _ = write!(
            line,
            "; tracked {seen} times (motion applied {applied}), lost {lost}"
        );
    }
    if moved.is_empty() {
        line.push_str("; object never moved");
    } else {
        let at_least = |v: &[f64], x: f64| v.iter().filter(|d| **d >= x).count();
        let _ = write!(
            line,
            "; object moved >= 1 mm at the end of {} of {} iterations (>= 1 cm: {}), \
             runs ending >= 1 cm away {} of {}, largest {:.1} mm, largest turn {:.4}",
            at_least(&moved, 0.001),
            moved.len(),
            at_least(&moved, 0.01),
            at_least(&final_moves, 0.01),
            runs.len(),
            1000.0 * moved.iter().copied().fold(0.0, f64::max),
            turned.iter().copied().fold(0.0, f64::max),
        );
    }
    line
}

/// What the updates after a faulty reading did to the belief near the
/// truth: the particle mass within 2 cm of the true centre before the
/// update (the previous iteration's, or the fitted belief's) and after it.
/// "Wiped" is a fall to less than a tenth. `None` when no update followed
/// a fault.
fn fault_updates_line(runs: &[(&TrialRecord, &StrategyRecord)]) -> Option<String> {
    // (before, after) per update, for false contacts and missed touches.
    let mut after_false: Vec<(f64, f64)> = Vec::new();
    let mut after_missed: Vec<(f64, f64)> = Vec::new();
    for (trial, run) in runs {
        let Setup::Fitted { belief, .. } = &trial.setup else {
            continue;
        };
        let mut before = belief.mass_within_2cm;
        for it in &run.iterations {
            let Some(after) = it.scoring.belief_after.as_ref() else {
                continue;
            };
            let pair = (before, after.mass_within_2cm);
            if it.scoring.false_contact {
                after_false.push(pair);
            } else if !it.scoring.missed_chains.is_empty() {
                after_missed.push(pair);
            }
            before = after.mass_within_2cm;
        }
    }
    if after_false.is_empty() && after_missed.is_empty() {
        return None;
    }
    let describe = |pairs: &[(f64, f64)]| {
        if pairs.is_empty() {
            return "none".to_owned();
        }
        let wiped = pairs.iter().filter(|(b, a)| *a < 0.1 * b).count();
        let mean =
            |pick: fn(&(f64, f64)) -> f64| pairs.iter().map(pick).sum::<f64>() / pairs.len() as f64;
        format!(
            "{} updates, mean mass within 2 cm of the truth {:.3} -> {:.3}, wiped (< 1/10) {}",
            pairs.len(),
            mean(|p| p.0),
            mean(|p| p.1),
            wiped
        )
    };
    Some(format!(
        "after a false contact: {}; after a missed touch: {}",
        describe(&after_false),
        describe(&after_missed)
    ))
}

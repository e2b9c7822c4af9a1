//! The projection bench's per-query latencies as histograms, one panel per number of contacts
//! (`docs/figures/bench-latency.svg`): the tail a 1 kHz controller pays, which the table's
//! percentiles summarise.

use wrenchwalk_io::plot::{PALETTE, Plot, stack};

use crate::bench::Latency;

/// Where the figure is written, relative to the workspace root.
pub(crate) const PATH: &str = "docs/figures/bench-latency.svg";

/// Bins per microsecond.
const BINS_PER_US: f64 = 4.0;

/// The histogram's edges: `[0, cap]` µs in bins of `1 / BINS_PER_US`; later queries are
/// counted in the last bin and said so in the panel's title.
fn histogram(samples: &[f64], cap: f64) -> Vec<u64> {
    let bins = (cap * BINS_PER_US).ceil().max(1.0) as usize;
    let mut counts = vec![0u64; bins];
    for &t in samples {
        let k = ((t * BINS_PER_US).floor().max(0.0) as usize).min(bins - 1);
        counts[k] += 1;
    }
    counts
}

/// The value below which a fraction `f` of the sorted `samples` lie (the table's percentile).
fn quantile(sorted: &[f64], f: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * f) as usize]
}

/// A vertical marker from 0 to `top` at `x`, labelled.
fn marker(p: &mut Plot, x: f64, top: f64, text: String, color: &'static str) {
    p.line(vec![[x, 0.0], [x, top]], color, 1.5, true);
    p.label([x, top], text, color);
}

/// The figure: per number of contacts, the share of queries per quarter-microsecond bin,
/// with the median, the p99 and (where the issue sets one) the p99 goal marked. `goals` gives
/// `(contacts, p99 goal in µs)`. The x range is common to all panels: up to the largest p99.9.
pub(crate) fn histograms(rows: &[Latency], goals: &[(u64, f64)]) -> String {
    let cap = rows
        .iter()
        .filter(|r| !r.samples.is_empty())
        .map(|r| quantile(&r.samples, 0.999))
        .fold(1.0, f64::max)
        .ceil();
    let panels: Vec<Plot> = rows
        .iter()
        .filter(|r| !r.samples.is_empty())
        .map(|r| {
            let counts = histogram(&r.samples, cap);
            let n = r.samples.len() as f64;
            let beyond = r.samples.iter().filter(|&&t| t >= cap).count();
            let title = if beyond > 0 {
                format!(
                    "{} contacts: {} queries ({} at {cap:.0} µs or more, in the last bin)",
                    r.contacts,
                    r.samples.len(),
                    beyond
                )
            } else {
                format!("{} contacts: {} queries", r.contacts, r.samples.len())
            };
            let mut p = Plot::new(title, 760.0, 200.0).labels("latency (µs)", "queries (%)");
            // A step outline: each bin a flat top between its edges.
            let mut outline = vec![[0.0, 0.0]];
            for (k, &c) in counts.iter().enumerate() {
                let share = 100.0 * c as f64 / n;
                let (a, b) = (k as f64 / BINS_PER_US, (k + 1) as f64 / BINS_PER_US);
                outline.push([a, share]);
                outline.push([b, share]);
            }
            outline.push([cap, 0.0]);
            let top = counts.iter().copied().max().unwrap_or(0) as f64 / n * 100.0;
            p.polygon(outline, PALETTE[0], PALETTE[0], 0.35);
            let (median, p99) = (quantile(&r.samples, 0.5), quantile(&r.samples, 0.99));
            marker(
                &mut p,
                median,
                top * 0.9,
                format!("median {median:.2} µs"),
                PALETTE[2],
            );
            marker(
                &mut p,
                p99,
                top * 0.6,
                format!("p99 {p99:.2} µs"),
                PALETTE[1],
            );
            if let Some(&(_, goal)) = goals.iter().find(|(c, _)| *c == r.contacts) {
                marker(
                    &mut p,
                    goal,
                    top * 0.35,
                    format!("p99 goal {goal} µs"),
                    PALETTE[4],
                );
            }
            p
        })
        .collect();
    stack(&panels)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(contacts: u64, samples: Vec<f64>) -> Latency {
        Latency {
            contacts,
            queries: samples.len() as u64,
            native_median: 0.0,
            native_p90: 0.0,
            native_p99: 0.0,
            iterations_median: 0,
            iterations_p90: 0,
            clarabel_median: 0.0,
            clarabel_p99: 0.0,
            samples,
        }
    }

    #[test]
    fn every_query_is_counted_once_and_the_tail_in_the_last_bin() {
        let samples = [0.1, 0.26, 0.26, 1.9, 7.0];
        let counts = histogram(&samples, 2.0);
        assert_eq!(counts.len(), 8);
        assert_eq!(counts.iter().sum::<u64>(), 5);
        assert_eq!(counts[0], 1);
        assert_eq!(counts[1], 2);
        assert_eq!(counts[7], 2, "1.9 µs and the 7 µs beyond the cap");
    }

    #[test]
    fn the_figure_has_a_panel_per_row_with_its_percentiles_and_goal() {
        let fast: Vec<f64> = (0..1000).map(|k| 1.0 + k as f64 / 1000.0).collect();
        let svg = histograms(&[row(8, fast.clone()), row(64, fast)], &[(8, 5.0)]);
        assert_eq!(svg.matches("contacts: 1000 queries").count(), 2);
        assert_eq!(svg.matches("median 1.50 µs").count(), 2);
        assert_eq!(svg.matches("p99 1.99 µs").count(), 2);
        assert_eq!(svg.matches("p99 goal 5 µs").count(), 1);
        assert!(svg.starts_with("<svg"));
    }
}

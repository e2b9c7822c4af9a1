//! The generator on the bundled scenarios.

use std::time::Instant;

use wrenchwalk_distance::AutoProjector;
use wrenchwalk_pattern::{Options, Scenario, generate};

fn scenario(name: &str) -> Scenario {
    Scenario::from_file(format!(
        "{}/../../fixtures/scenarios/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn flat_ground_completes() {
    let s = scenario("flat");
    let start = Instant::now();
    let g = generate(&s, &AutoProjector::default(), &Options::default()).unwrap();
    eprintln!(
        "{} samples, {:.2} s walked, generated in {:?}",
        g.pattern.samples.len(),
        g.pattern.duration(),
        start.elapsed()
    );
    let p = &g.pattern;
    let (first, last) = (p.samples.first().unwrap(), p.samples.last().unwrap());
    assert_eq!(first.com.velocity.norm(), 0.0);
    assert_eq!(last.com.velocity.norm(), 0.0);
    assert_eq!(last.phase, wrenchwalk_pattern::Phase::End);
    // Every phase keeps a positive margin.
    for (phase, stats) in &g.stats {
        assert!(stats.min_margin > 0.0, "{phase:?}: {stats:?}");
    }
    // Time runs forward; the CoM moves continuously.
    for w in p.samples.windows(2) {
        assert!(w[1].t > w[0].t);
        assert!((w[1].com.position - w[0].com.position).norm() < 0.05);
    }
}

//! A 64-link planar chain closed at its tip (62 degrees of freedom; the model of
//! benches/data, 1 m links of 1 kg, a regular 65-gon at rest) falls under gravity
//! for 2 s in the Baumgarte DAE with Dormand–Prince 5(4) at rtol = atol = 1e-10.
//! Nothing dissipates, so T + V is conserved: the relative change (to max(|E0|,
//! max T)) stays below 1e-9 while the chain gains over 1 kJ of kinetic energy, and
//! the loop stays closed to 1e-9 m.

use compound::simulation::scenario::load_scenario;
use std::path::PathBuf;

#[test]
fn closed_chain_of_64_links_conserves_energy_over_2_s() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("compound_chain64_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model = root.join("benches/data/chain64_closed.urdf");
    let scenario = dir.join("chain64.yaml");
    std::fs::write(
        &scenario,
        format!(
            "name: chain64_conservative\nmodel: {}\nduration: 2.0\nformulation: baumgarte\n\
             integrator: {{method: dopri54, rtol: 1.0e-10, atol: 1.0e-10}}\n\
             record: {{dt: 0.01}}\nconvergence_check: false\n",
            model.display()
        ),
    )
    .unwrap();
    let scn = load_scenario(&scenario).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scn.model.nq(), 64);
    assert_eq!(scn.model.nq() - scn.model.nc(), 62, "62 degrees of freedom");
    let run = scn.run(&mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let tr = &run.trajectory;
    assert!((tr.t.last().unwrap() - 2.0).abs() < 1e-12);
    let drift = tr.energy_drift();
    let t_max = tr.kinetic.iter().copied().fold(0.0, f64::max);
    let residual = tr.residual.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "chain64: energy drift {drift:.2e}, max T {t_max:.1} J, max |Φ| {residual:.1e}, {} steps",
        tr.stats.steps
    );
    assert!(t_max > 1000.0, "the chain falls: max T = {t_max} J");
    assert!(drift < 1e-9, "relative energy drift {drift:e}");
    assert!(residual < 1e-9, "max |Φ| = {residual:e}");
    std::fs::remove_dir_all(&dir).ok();
}

//! Every figure of the full benchmark and of the full human batch is drawn. `Figure::save_png`
//! refuses to write a figure whose legend, annotations or line labels would cover plotted
//! data (`figure::FigureError::Crowded`), so a figure that is missing here is one whose
//! boxes found no room clear of the data.
//!
//! Release builds only: the full runs take about 11 s and 55 s there and many minutes in a
//! debug build; `scripts/test-complete.sh` runs this file with `--release`.
#![cfg(not(debug_assertions))]

#[path = "support/png.rs"]
mod png;
mod support;
use png::assert_png;
use support::musclebench;

#[test]
fn every_figure_of_the_full_benchmark_is_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let (ok, stdout, stderr) =
        musclebench(&["run", "all", "--quiet", "--out", out.to_str().unwrap()]);
    assert!(ok, "stdout: {stdout}\nstderr: {stderr}");
    // The paper's figures (Figs 3–6, 8, 9 and appendix Figs C.10, C.11, D.12).
    for figure in [
        "force_length/fig3.png",
        "force_velocity/fig4.png",
        "active_lengthening/fig5_9mmps.png",
        "active_lengthening/figC10_27mmps.png",
        "active_lengthening/figC11_3mmps.png",
        "active_lengthening/fig6_injury.png",
        "active_lengthening/fig6_injury_time.png",
        "impedance/fig8_1p6mm_90hz.png",
        "impedance/figD12_1p6mm_15hz.png",
        "impedance/fig9_stiffness_damping.png",
    ] {
        assert_png(&out.join(figure));
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        !report.lines().any(|line| line.starts_with("- figure")),
        "a figure was skipped:\n{report}"
    );
}

#[test]
fn every_figure_of_the_full_human_batch_is_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("human");
    let (ok, stdout, stderr) = musclebench(&["human", "--quiet", "--out", out.to_str().unwrap()]);
    assert!(ok, "stdout: {stdout}\nstderr: {stderr}");
    for figure in [
        "sled_2g5_head_excursion.png",
        "sled_5g_head_excursion.png",
        "fall_impact_velocities.png",
    ] {
        assert_png(&out.join(figure));
    }
}

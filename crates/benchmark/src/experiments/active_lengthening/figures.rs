//! The figures: Fig 5 (9 mm/s), C.10 (27 mm/s) and C.11 (3 mm/s) — per model the time series
//! of the three stretches and the passive ramp against the data, and their force-length view —
//! and Fig 6, the 52 mm stretches against the injury thresholds.

use std::path::{Path, PathBuf};

use figure::{Color, Figure, Panel, Series, SeriesStyle};

use crate::experiment::ModelRuns;
use crate::figure_style::{EXPERIMENT_COLOR, model_color};

use super::data::{Figure7Panel, InjuryThresholds};
use super::metrics::ModelMetrics;
use super::trials::{LengtheningTrial, STRETCHES_MM, Speed, TrialKind};

/// Figures written and figures that failed.
pub struct Drawn {
    /// Files written.
    pub written: Vec<PathBuf>,
    /// `figure X: reason` for each figure that could not be drawn.
    pub skipped: Vec<String>,
}

/// `color` mixed with white by `fraction` (0 keeps it, 1 gives white).
fn lighter(color: Color, fraction: f64) -> Color {
    let mix = |c: u8| (f64::from(c) + (255.0 - f64::from(c)) * fraction).round() as u8;
    Color::rgb(mix(color.r), mix(color.g), mix(color.b))
}

/// Shades of the 9, 6 and 3 mm stretches.
const STRETCH_SHADES: [f64; 3] = [0.0, 0.35, 0.6];

/// `(x[i], y[i])` for every sample.
fn points(x: &[f64], y: &[f64], scale: f64) -> Vec<(f64, f64)> {
    x.iter().zip(y).map(|(x, y)| (*x, y * scale)).collect()
}

/// The time-series panel of one model at one speed.
fn time_panel(
    run: &ModelRuns,
    metrics: &ModelMetrics,
    s: usize,
    panel: Option<&Figure7Panel>,
) -> Panel {
    let speed = Speed::ALL[s];
    let color = model_color(metrics.model);
    let mut p = Panel::new(
        format!("{} {} mm/s: force", metrics.model, speed.nominal_mm_per_s()),
        "time (s)",
        "force (N)",
    );
    if let Some(panel) = panel {
        for (k, trace) in panel.ramps.iter().enumerate() {
            p.series.push(Series::new(
                format!("HL2002 {:.0} mm", STRETCHES_MM[k]),
                points(&trace.time_s, &trace.force_n, 1.0),
                SeriesStyle::Line,
                lighter(EXPERIMENT_COLOR, STRETCH_SHADES[k] + 0.2),
            ));
        }
        p.series.push(Series::new(
            "HL2002 passive",
            points(&panel.passive_ramp.time_s, &panel.passive_ramp.force_n, 1.0),
            SeriesStyle::Dashed,
            lighter(EXPERIMENT_COLOR, 0.5),
        ));
    }
    for (k, stretch_mm) in STRETCHES_MM.iter().enumerate() {
        let trial = LengtheningTrial::new(
            TrialKind::ActiveRamp {
                stretch_mm: *stretch_mm,
            },
            speed,
        );
        if let Some(r) = run.trial(&trial.id()) {
            p.series.push(Series::new(
                format!("{stretch_mm:.0} mm"),
                points(&r.record.time_s, &r.record.force_n, 1.0),
                SeriesStyle::Line,
                lighter(color, STRETCH_SHADES[k]),
            ));
        }
        if let Some(m) = &metrics.ramps[s][k] {
            let mut line = format!("{stretch_mm:.0} mm: f(te) {:.1} N", m.end_of_ramp_force_n);
            if let Some(r) = m.rmse {
                line.push_str(&format!(
                    ", RMSE {:.1}/{:.1}/{:.1} N",
                    r.ramp_n, r.hold_n, r.deactivated_n
                ));
            }
            p.annotations.push(line);
        }
    }
    let passive = LengtheningTrial::new(TrialKind::PassiveRamp, speed);
    if let Some(r) = run.trial(&passive.id()) {
        p.series.push(Series::new(
            "passive",
            points(&r.record.time_s, &r.record.force_n, 1.0),
            SeriesStyle::Dashed,
            color,
        ));
    }
    p
}

/// The force-length panel of one model at one speed.
fn force_length_panel(
    metrics: &ModelMetrics,
    s: usize,
    experimental: Option<&[Vec<(f64, f64)>; 3]>,
) -> Panel {
    let speed = Speed::ALL[s];
    let color = model_color(metrics.model);
    let mut p = Panel::new(
        format!(
            "{} {} mm/s: force-length",
            metrics.model,
            speed.nominal_mm_per_s()
        ),
        "CE length (l/lo)",
        "force (f/fo)",
    );
    if let Some(curves) = experimental {
        for (k, curve) in curves.iter().enumerate() {
            // Markers: the noisy length samples reverse direction between samples.
            p.series.push(Series::new(
                format!("HL2002 {:.0} mm", STRETCHES_MM[k]),
                curve.clone(),
                SeriesStyle::Markers,
                lighter(EXPERIMENT_COLOR, STRETCH_SHADES[k] + 0.2),
            ));
        }
    }
    for (k, stretch_mm) in STRETCHES_MM.iter().enumerate() {
        if let Some(m) = &metrics.ramps[s][k] {
            p.series.push(Series::new(
                format!("{stretch_mm:.0} mm"),
                m.force_length.clone(),
                SeriesStyle::Line,
                lighter(color, STRETCH_SHADES[k]),
            ));
            p.annotations.push(format!(
                "{stretch_mm:.0} mm: f(te) {:.2} fo",
                m.end_of_ramp_force_fo
            ));
        }
    }
    p
}

/// Fig 5 / C.10 / C.11 for one speed: rows = models, columns = time series, force-length.
fn ramp_figure(
    runs: &[ModelRuns],
    models: &[ModelMetrics],
    s: usize,
    panels: Option<&[Figure7Panel; 3]>,
    experimental_force_length: Option<&[Vec<(f64, f64)>; 3]>,
) -> Figure {
    let speed = Speed::ALL[s];
    let mut figure_panels = Vec::new();
    for (run, metrics) in runs.iter().zip(models) {
        figure_panels.push(time_panel(run, metrics, s, panels.map(|p| &p[s])));
        figure_panels.push(force_length_panel(metrics, s, experimental_force_length));
    }
    Figure::new(
        format!(
            "Active lengthening at {} mm/s: 9, 6 and 3 mm stretches ending at +9 mm (HL2002)",
            speed.nominal_mm_per_s()
        ),
        2,
        figure_panels,
    )
}

fn threshold_lines(thresholds: InjuryThresholds) -> Vec<(f64, String)> {
    thresholds
        .named()
        .iter()
        .map(|(name, value)| (*value, format!("{name} {value} fo")))
        .collect()
}

/// Fig 6: rows = models, columns = speeds; force/f_o against normalised CE length of the
/// active (solid) and passive (dashed) 52 mm stretches with the active thresholds.
fn injury_figure(runs: &[ModelRuns], models: &[ModelMetrics]) -> Figure {
    let mut panels = Vec::new();
    for (run, metrics) in runs.iter().zip(models) {
        let color = model_color(metrics.model);
        let f_o = super::trials::hl2002_maximum_force_n();
        for (s, speed) in Speed::ALL.iter().enumerate() {
            let mut p = Panel::new(
                format!(
                    "{} 52 mm at {} mm/s",
                    metrics.model,
                    speed.nominal_mm_per_s()
                ),
                "CE length (l/lo)",
                "force (f/fo)",
            );
            for (kind, style, label) in [
                (TrialKind::Injury, SeriesStyle::Line, "active"),
                (TrialKind::PassiveInjury, SeriesStyle::Dashed, "passive"),
            ] {
                if let Some(r) = run.trial(&LengtheningTrial::new(kind, *speed).id()) {
                    p.series.push(Series::new(
                        label,
                        points(&r.record.ce_length_norm, &r.record.force_n, 1.0 / f_o),
                        style,
                        color,
                    ));
                }
            }
            p.horizontal_lines = threshold_lines(InjuryThresholds::ACTIVE);
            if let Some(m) = &metrics.injury[s] {
                for ((name, _), crossing) in
                    InjuryThresholds::ACTIVE.named().iter().zip(&m.crossings)
                {
                    p.annotations.push(match crossing {
                        Some(c) => format!("{name} at l/lo {:.3}", c.length_norm),
                        None => format!("{name} never reached"),
                    });
                }
            }
            panels.push(p);
        }
    }
    Figure::new(
        "52 mm stretches against the active-lengthening injury thresholds (Fig 6 style)",
        3,
        panels,
    )
}

/// Fig 6, time domain: per speed, force/f_o of the three models against time with the
/// activation-weighted thresholds `a(t)(active − passive) + passive` of the deck activation.
fn injury_time_figure(runs: &[ModelRuns], models: &[ModelMetrics]) -> Figure {
    let f_o = super::trials::hl2002_maximum_force_n();
    let mut panels = Vec::new();
    for speed in Speed::ALL {
        let trial = LengtheningTrial::new(TrialKind::Injury, speed);
        let mut p = Panel::new(
            format!("52 mm at {} mm/s", speed.nominal_mm_per_s()),
            "time (s)",
            "force (f/fo)",
        );
        for (run, metrics) in runs.iter().zip(models) {
            if let Some(r) = run.trial(&trial.id()) {
                p.series.push(Series::new(
                    metrics.model.name(),
                    points(&r.record.time_s, &r.record.force_n, 1.0 / f_o),
                    SeriesStyle::Line,
                    model_color(metrics.model),
                ));
            }
        }
        let control = trial.control();
        let times = crate::analysis::interpolate::linspace(0.0, trial.timing.duration_s(), 2000);
        for (i, name) in ["mild", "major", "rupture"].iter().enumerate() {
            let curve = times
                .iter()
                .map(|&t| {
                    let blended = InjuryThresholds::blended(control.at(t));
                    (
                        t,
                        [blended.mild_fo, blended.major_fo, blended.rupture_fo][i],
                    )
                })
                .collect();
            p.series.push(Series::new(
                format!("{name} threshold"),
                curve,
                SeriesStyle::Dashed,
                lighter(EXPERIMENT_COLOR, 0.25 * i as f64),
            ));
        }
        panels.push(p);
    }
    Figure::new(
        "52 mm stretches in time with the activation-weighted injury thresholds",
        3,
        panels,
    )
}

fn save(figure: &Figure, path: PathBuf, drawn: &mut Drawn) {
    match figure.save_png(&path) {
        Ok(()) => drawn.written.push(path),
        Err(e) => drawn
            .skipped
            .push(format!("figure {}: {e}", path.display())),
    }
}

/// The file name of the ramp figure of a speed, after the paper's numbering.
pub fn ramp_figure_name(speed: Speed) -> &'static str {
    match speed {
        Speed::Slow => "figC11_3mmps.png",
        Speed::Medium => "fig5_9mmps.png",
        Speed::Fast => "figC10_27mmps.png",
    }
}

/// File name of the Fig 6 force-length figure.
pub const INJURY_FIGURE: &str = "fig6_injury.png";
/// File name of the Fig 6 time-domain figure.
pub const INJURY_TIME_FIGURE: &str = "fig6_injury_time.png";

/// Draws every figure whose trials ran into `out_dir`.
pub fn draw_all(
    out_dir: &Path,
    runs: &[ModelRuns],
    models: &[ModelMetrics],
    panels: Option<&[Figure7Panel; 3]>,
    experimental: Option<&[super::metrics::ExperimentalMetrics; 3]>,
) -> Drawn {
    let mut drawn = Drawn {
        written: Vec::new(),
        skipped: Vec::new(),
    };
    if let Err(e) = std::fs::create_dir_all(out_dir) {
        drawn.skipped.push(format!(
            "figures of active_lengthening: cannot create {}: {e}",
            out_dir.display()
        ));
        return drawn;
    }
    for (s, speed) in Speed::ALL.iter().enumerate() {
        if models
            .iter()
            .all(|m| m.ramps[s].iter().all(Option::is_none))
        {
            continue;
        }
        let figure = ramp_figure(
            runs,
            models,
            s,
            panels,
            experimental.map(|e| &e[s].force_length),
        );
        save(&figure, out_dir.join(ramp_figure_name(*speed)), &mut drawn);
    }
    if models.iter().any(|m| m.injury.iter().any(Option::is_some)) {
        save(
            &injury_figure(runs, models),
            out_dir.join(INJURY_FIGURE),
            &mut drawn,
        );
        save(
            &injury_time_figure(runs, models),
            out_dir.join(INJURY_TIME_FIGURE),
            &mut drawn,
        );
    }
    drawn
}

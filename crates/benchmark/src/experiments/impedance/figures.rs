//! The figures of the impedance benchmark: paper Fig 8 (90 Hz) and D.12 (15 Hz), one column
//! per model with the time-domain force and its spring-damper fit, gain, phase and
//! coherence against Kirsch Fig 3; and Fig 9, stiffness and damping against nominal force
//! with the Kirsch Fig 12 points and reference lines.

use std::path::{Path, PathBuf};

use figure::{Color, Figure, FigureError, Panel, Series, SeriesStyle};

use crate::analysis::impedance::{
    ImpedanceEstimate, KIRSCH_DAMPING_N_S_PER_MM, KIRSCH_STIFFNESS_N_PER_MM, ReferenceLine,
    SAMPLE_INTERVAL_S,
};
use crate::figure_style::{EXPERIMENT_COLOR, model_color};

use super::analysis::{Fig3Metrics, ModelAnalysis, TrialAnalysis};
use super::data::{Curve, KirschData};
use super::trials::Perturbation;

/// The stretch of the record the time-domain panels show, s: half a second, so that the
/// 3 ms samples stay apart (the VAF covers the whole record).
const TIME_WINDOW_S: (f64, f64) = (2.0, 2.5);

/// The second Kirsch muscle (medial gastrocnemius) of Fig 12, a lighter grey.
const SECOND_MUSCLE_COLOR: Color = Color::rgb(150, 150, 150);

fn kirsch_series(label: &str, curve: &Curve) -> Series {
    Series::new(
        label,
        curve.points(),
        SeriesStyle::Markers,
        EXPERIMENT_COLOR,
    )
}

/// The frequency-response figure of one 1.6 mm perturbation (Fig 8 for 90 Hz, D.12 for
/// 15 Hz), written to `file`.
///
/// # Errors
/// The figure module's, when the figure cannot be drawn or written.
pub fn frequency_response_figure(
    perturbation: Perturbation,
    models: &[ModelAnalysis],
    kirsch: Option<&KirschData>,
    coherence_threshold: f64,
    file: &Path,
) -> Result<PathBuf, FigureError> {
    let experiment = kirsch.and_then(|k| k.fig3(perturbation));
    let columns: Vec<[Panel; 4]> = models
        .iter()
        .map(|model| {
            let (trial, metrics) = model.fig3(perturbation);
            let mut panels = model_panels(model.model, trial, metrics, perturbation);
            if let Some(curves) = experiment {
                panels[1]
                    .series
                    .push(kirsch_series("KBR1994", &curves.gain_n_per_mm));
                panels[2]
                    .series
                    .push(kirsch_series("KBR1994", &curves.phase_deg));
                panels[3]
                    .series
                    .push(kirsch_series("KBR1994", &curves.coherence_squared));
            }
            panels[3].horizontal_lines.push((
                coherence_threshold,
                format!("threshold {coherence_threshold}"),
            ));
            panels
        })
        .collect();
    let panels = by_rows(columns);
    let title = format!(
        "Impedance, ±{} mm {} Hz perturbation at 5 N (paper Fig {})",
        perturbation.amplitude_mm(),
        perturbation.cutoff_hz(),
        match perturbation {
            Perturbation::Narrow1p6mm15Hz => "D.12",
            _ => "8",
        }
    );
    Figure::new(title, models.len().max(1), panels).save_png(file)?;
    Ok(file.to_path_buf())
}

/// The four panels of one model's column: time domain, gain, phase, coherence.
fn model_panels(
    model: muscle::ModelId,
    trial: Option<&TrialAnalysis>,
    metrics: &Fig3Metrics,
    perturbation: Perturbation,
) -> [Panel; 4] {
    let color = model_color(model);
    let mut time = Panel::new(
        format!("{model}: force, {}–{} s", TIME_WINDOW_S.0, TIME_WINDOW_S.1),
        "time (s)",
        "force − offset (N)",
    );
    time.x_range = Some(TIME_WINDOW_S);
    let mut gain = Panel::new(format!("{model}: gain"), "frequency (Hz)", "gain (N/mm)");
    let mut phase = Panel::new(format!("{model}: phase"), "frequency (Hz)", "phase (deg)");
    let mut coherence = Panel::new(
        format!("{model}: coherence²"),
        "frequency (Hz)",
        "coherence squared",
    );
    let frequency_range = Some((0.0, perturbation.cutoff_hz() * 1.1));
    gain.x_range = frequency_range;
    phase.x_range = frequency_range;
    coherence.x_range = frequency_range;
    coherence.y_range = Some((0.0, 1.05));
    match trial.and_then(TrialAnalysis::estimate) {
        Some(estimate) => {
            add_time_series(&mut time, estimate, color);
            add_frequency_series(&mut gain, &mut phase, &mut coherence, estimate, color);
            time.annotations = vec![
                format!("VAF {:.0} %", 100.0 * estimate.variance_accounted_for),
                format!(
                    "K {:.3} N/mm, D {:.4} N s/mm",
                    estimate.spring_damper.stiffness_n_per_mm(),
                    estimate.spring_damper.damping_n_s_per_mm()
                ),
            ];
            gain.annotations = rmse_note("gain RMSE", metrics.gain_rmse_n_per_mm, "N/mm", 2);
            phase.annotations = rmse_note("phase RMSE", metrics.phase_rmse_deg, "deg", 1);
            coherence.annotations = vec![format!(
                "analysed from {:.2} Hz",
                estimate.lowest_coherent_frequency_hz()
            )];
        }
        None => {
            let why = match trial {
                None => "trial not run".to_string(),
                Some(_) => "no coherent analysis band".to_string(),
            };
            time.annotations = vec![why];
        }
    }
    [time, gain, phase, coherence]
}

fn rmse_note(what: &str, value: Option<f64>, unit: &str, decimals: usize) -> Vec<String> {
    value
        .map(|v| vec![format!("{what} {v:.decimals$} {unit}")])
        .unwrap_or_default()
}

fn add_time_series(panel: &mut Panel, estimate: &ImpedanceEstimate, color: Color) {
    let time = |i: usize| (i + 1) as f64 * SAMPLE_INTERVAL_S;
    let measured = estimate
        .trial
        .force_n
        .iter()
        .enumerate()
        .map(|(i, f)| (time(i), *f))
        .collect();
    let fitted = estimate
        .model_force_n
        .iter()
        .enumerate()
        .map(|(i, f)| (time(i), *f))
        .collect();
    panel
        .series
        .push(Series::new("model", measured, SeriesStyle::Line, color));
    panel.series.push(Series::new(
        "K x + D dx/dt",
        fitted,
        SeriesStyle::Dashed,
        EXPERIMENT_COLOR,
    ));
}

fn add_frequency_series(
    gain: &mut Panel,
    phase: &mut Panel,
    coherence: &mut Panel,
    estimate: &ImpedanceEstimate,
    color: Color,
) {
    let band = estimate.band.bins();
    let band_frequencies = estimate.band_frequencies_hz();
    let pairs = |values: &[f64], scale: f64| -> Vec<(f64, f64)> {
        band_frequencies
            .iter()
            .zip(values)
            .map(|(f, v)| (*f, v * scale))
            .collect()
    };
    let degrees = 180.0 / std::f64::consts::PI;
    gain.series.push(Series::new(
        "model",
        pairs(&estimate.gain_n_per_m[band.clone()], 1e-3),
        SeriesStyle::Line,
        color,
    ));
    gain.series.push(Series::new(
        "K + iωD",
        pairs(&estimate.model_gain_n_per_m, 1e-3),
        SeriesStyle::Dashed,
        color,
    ));
    phase.series.push(Series::new(
        "model",
        pairs(&estimate.phase_rad[band.clone()], degrees),
        SeriesStyle::Line,
        color,
    ));
    phase.series.push(Series::new(
        "K + iωD",
        pairs(&estimate.model_phase_rad, degrees),
        SeriesStyle::Dashed,
        color,
    ));
    let last_bin = estimate.band.highest_allowed_bin;
    let all_coherence = estimate
        .frequencies_hz
        .iter()
        .zip(&estimate.coherence_squared)
        .take(last_bin + 1)
        .map(|(f, c)| (*f, *c))
        .collect();
    coherence.series.push(Series::new(
        "model",
        all_coherence,
        SeriesStyle::Line,
        color,
    ));
}

/// Fig 9: stiffness (top row) and damping (bottom row) against nominal force, one column per
/// model, written to `file`.
///
/// # Errors
/// The figure module's, when the figure cannot be drawn or written.
pub fn stiffness_damping_figure(
    models: &[ModelAnalysis],
    kirsch: Option<&KirschData>,
    file: &Path,
) -> Result<PathBuf, FigureError> {
    let columns: Vec<[Panel; 2]> = models
        .iter()
        .map(|model| series_panels(model, kirsch))
        .collect();
    let panels = by_rows(columns);
    Figure::new(
        "Stiffness and damping against nominal force, ±0.8 mm 35 Hz (paper Fig 9)",
        models.len().max(1),
        panels,
    )
    .save_png(file)?;
    Ok(file.to_path_buf())
}

fn series_panels(model: &ModelAnalysis, kirsch: Option<&KirschData>) -> [Panel; 2] {
    let color = model_color(model.model);
    let mut stiffness = Panel::new(
        format!("{}: stiffness", model.model),
        "nominal force (N)",
        "K (N/mm)",
    );
    let mut damping = Panel::new(
        format!("{}: damping", model.model),
        "nominal force (N)",
        "D (N s/mm)",
    );
    if let Some(kirsch) = kirsch {
        for (muscle, muscle_color) in kirsch
            .fig12
            .iter()
            .zip([EXPERIMENT_COLOR, SECOND_MUSCLE_COLOR])
        {
            let label = format!("KBR1994 {}", muscle.name.replace('_', " "));
            stiffness.series.push(Series::new(
                label.clone(),
                muscle.stiffness_n_per_mm.points(),
                SeriesStyle::Markers,
                muscle_color,
            ));
            damping.series.push(Series::new(
                label,
                muscle.damping_n_s_per_mm.points(),
                SeriesStyle::Markers,
                muscle_color,
            ));
        }
    }
    let max_force = model
        .series
        .iter()
        .map(|t| t.nominal_force_n)
        .fold(12.0, f64::max);
    stiffness
        .series
        .push(line_series(&KIRSCH_STIFFNESS_N_PER_MM, max_force));
    damping
        .series
        .push(line_series(&KIRSCH_DAMPING_N_S_PER_MM, max_force));
    let points = |value: fn(&TrialAnalysis) -> Option<f64>| -> Vec<(f64, f64)> {
        model
            .series
            .iter()
            .filter_map(|t| Some((t.nominal_force_n, value(t)?)))
            .collect()
    };
    stiffness.series.push(Series::new(
        model.model.name(),
        points(TrialAnalysis::stiffness_n_per_mm),
        SeriesStyle::LineWithMarkers,
        color,
    ));
    damping.series.push(Series::new(
        model.model.name(),
        points(TrialAnalysis::damping_n_s_per_mm),
        SeriesStyle::LineWithMarkers,
        color,
    ));
    let metrics = &model.series_metrics;
    stiffness.annotations = rmse_note("RMSE", metrics.stiffness_rmse_n_per_mm, "N/mm", 2);
    damping.annotations = rmse_note("RMSE", metrics.damping_rmse_n_s_per_mm, "N s/mm", 4);
    if let (Some(low), Some(high)) = (metrics.vaf_min, metrics.vaf_max) {
        stiffness
            .annotations
            .push(format!("VAF {:.0}–{:.0} %", 100.0 * low, 100.0 * high));
    }
    [stiffness, damping]
}

fn line_series(line: &ReferenceLine, max_force_n: f64) -> Series {
    Series::new(
        "KBR1994 LSQ",
        vec![
            (0.0, line.value_at(0.0)),
            (max_force_n, line.value_at(max_force_n)),
        ],
        SeriesStyle::Dashed,
        EXPERIMENT_COLOR,
    )
}

/// The panels of per-model columns, row by row (the figure grid fills rows first).
fn by_rows<const ROWS: usize>(columns: Vec<[Panel; ROWS]>) -> Vec<Panel> {
    let mut rows: Vec<Vec<Panel>> = (0..ROWS).map(|_| Vec::new()).collect();
    for column in columns {
        for (row, panel) in rows.iter_mut().zip(column) {
            row.push(panel);
        }
    }
    rows.into_iter().flatten().collect()
}

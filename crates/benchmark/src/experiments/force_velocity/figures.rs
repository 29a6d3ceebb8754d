//! Figure 4 of the paper, redrawn: per model (columns) the force-velocity curves at maximal
//! and sub-maximal activation with the testing data and the Hill fits (A–C), and the force
//! during the shortening (D–F) and lengthening (G–I) time-series trials against Herzog &
//! Leonard (1997).

use std::path::Path;

use figure::{Color, Figure, FigureError, Panel, Series, SeriesStyle};

use crate::analysis::hill::HillCurve;
use crate::analysis::interpolate::linspace;
use crate::figure_style::{EXPERIMENT_COLOR, model_color};

use super::analysis::JoyceRackFits;
use super::results::ModelResults;
use super::testing_data::{
    ForceVelocityData, JOYCE_RACK_ISOMETRIC_35_KG, JOYCE_RACK_SUBMAX_VMAX_FRACTION,
    JOYCE_RACK_VMAX_MM_PER_S,
};
use super::trials::{Level, RampTrial, TIME_SERIES_TRIALS};

/// Colours of the testing data sets (greys and a brown), in the pool's order.
const POOL_COLORS: [Color; 3] = [
    Color::rgb(120, 120, 120),
    Color::rgb(40, 40, 40),
    Color::rgb(140, 90, 40),
];

/// Colour of Joyce & Rack's 4/s curve.
const JOYCE_RACK_4_COLOR: Color = Color::rgb(150, 40, 150);

/// Points along a Hill curve from its `v_max` to zero velocity, velocity and force divided
/// by `velocity_unit` and `force_unit`.
fn hill_points(curve: &HillCurve, velocity_unit: f64, force_unit: f64) -> Vec<(f64, f64)> {
    linspace(curve.max_shortening_velocity, 0.0, 60)
        .into_iter()
        .map(|v| (v / velocity_unit, curve.force(v) / force_unit))
        .collect()
}

fn sorted(mut points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    points
}

fn fmt(value: Option<f64>) -> String {
    value.map_or_else(|| "n/a".to_string(), |v| format!("{v:.3}"))
}

/// Panel A–C of one model.
fn force_velocity_panel(
    letter: char,
    model: &ModelResults,
    data: Option<&ForceVelocityData>,
    joyce_rack: Option<&JoyceRackFits>,
) -> Panel {
    let color = model_color(model.model);
    let mut panel = Panel::new(
        format!("{letter}. {} force-velocity", model.model),
        "v / v_max",
        "(f - f_passive) / f_o",
    );
    panel.x_range = Some((-1.1, 0.7));
    if let Some(data) = data {
        for (set, pool_color) in data.testing_pool.iter().zip(POOL_COLORS) {
            panel.series.push(Series::new(
                set.label,
                set.points.clone(),
                SeriesStyle::Markers,
                pool_color,
            ));
        }
        panel.series.push(Series::new(
            "JR1969 4/s",
            data.joyce_rack_4_per_s.clone(),
            SeriesStyle::Markers,
            JOYCE_RACK_4_COLOR,
        ));
    }
    if let Some(fits) = joyce_rack {
        panel.series.push(Series::new(
            "JR1969 4/s Hill fit",
            hill_points(
                &fits.rate_4,
                JOYCE_RACK_VMAX_MM_PER_S,
                JOYCE_RACK_ISOMETRIC_35_KG,
            ),
            SeriesStyle::Dashed,
            JOYCE_RACK_4_COLOR,
        ));
    }
    for (level, style, label) in [
        (Level::Maximal, SeriesStyle::LineWithMarkers, "max."),
        (Level::Submaximal, SeriesStyle::LineWithMarkers, "sub-max."),
    ] {
        let curve = sorted([model.curve(level, true), model.curve(level, false)].concat());
        panel.series.push(Series::new(
            format!("{} {label}", model.model),
            curve,
            style,
            color,
        ));
    }
    for (i, fit) in [&model.hill_max, &model.hill_submax]
        .into_iter()
        .flatten()
        .enumerate()
    {
        panel.series.push(Series::new(
            if i == 0 {
                format!("{} Hill fits", model.model)
            } else {
                String::new()
            },
            hill_points(&fit.curve, 1.0, 1.0),
            SeriesStyle::Dashed,
            color,
        ));
    }
    panel.annotations.push(format!(
        "v_max,sub {} (JR1969 {JOYCE_RACK_SUBMAX_VMAX_FRACTION})",
        fmt(model.submax_vmax_fraction())
    ));
    if let Some(pool) = &model.pool {
        panel.annotations.push(format!(
            "RMSE conc. {} ecc. {} f_o",
            fmt(pool.concentric.map(|c| c.rmse_fo)),
            fmt(pool.eccentric.map(|c| c.rmse_fo))
        ));
    }
    panel
}

/// Panel D–I: one time-series trial, every model against its Herzog & Leonard (1997) trace.
fn time_series_panel(letter: char, trial: RampTrial, models: &[ModelResults]) -> Panel {
    let ramp = trial.ramp();
    let mut panel = Panel::new(
        format!(
            "{letter}. {} ({:+.1} mm/s)",
            trial.id(),
            ramp.velocity_mm_per_s()
        ),
        "time (s)",
        "f / f_o",
    );
    panel.x_range = Some((1.0, 4.1));
    panel.y_range = Some(if ramp.is_shortening() {
        (0.0, 1.1)
    } else {
        (0.6, 1.2)
    });
    let results = models
        .iter()
        .filter_map(|m| Some((m, m.time_series.iter().find(|t| t.trial == trial)?)));
    let mut experiment_drawn = false;
    for (model, result) in results {
        if let Some(experiment) = result.experiment.as_ref() {
            if !experiment_drawn {
                panel.series.push(Series::new(
                    format!("HL1997 {} / 41.66 N", experiment.curve),
                    experiment.trace.clone(),
                    SeriesStyle::Dashed,
                    EXPERIMENT_COLOR,
                ));
                experiment_drawn = true;
            }
            panel.annotations.push(format!(
                "{}: ramp {} post {}",
                model.model,
                fmt(experiment.rmse.ramp_fo),
                fmt(experiment.rmse.post_ramp_fo)
            ));
        }
        panel.series.push(Series::new(
            model.model.name(),
            result.model_force.clone(),
            SeriesStyle::Line,
            model_color(model.model),
        ));
    }
    panel
}

/// The panel letter of position `index` (A, B, …).
fn letter(index: usize) -> char {
    u8::try_from(index)
        .ok()
        .and_then(|i| b'A'.checked_add(i))
        .map_or('?', char::from)
}

/// Draws the figure to `path`: a row of force-velocity panels (one per model), a row of the
/// shortening and a row of the lengthening time-series trials.
pub fn write_figure(
    models: &[ModelResults],
    data: Option<&ForceVelocityData>,
    joyce_rack: Option<&JoyceRackFits>,
    path: &Path,
) -> Result<(), FigureError> {
    let columns = models.len().max(TIME_SERIES_TRIALS.len() / 2);
    let mut panels = Vec::with_capacity(3 * columns);
    for (i, model) in models.iter().enumerate() {
        panels.push(force_velocity_panel(letter(i), model, data, joyce_rack));
    }
    panels.resize_with(columns, Panel::default);
    for row in TIME_SERIES_TRIALS.chunks(TIME_SERIES_TRIALS.len() / 2) {
        for trial in row {
            panels.push(time_series_panel(letter(panels.len()), *trial, models));
        }
        panels.resize_with(panels.len().next_multiple_of(columns), Panel::default);
    }
    Figure::new(
        "Force-velocity (HL1997): curves (A-C) and time series (D-I)",
        columns,
        panels,
    )
    .save_png(path)
}

//! Fig 3 of the paper: per model (rows) the passive force-length curve with Rode's passive
//! points (A), the maximal and sub-maximal active curves with the testing data (B), and the
//! force of the `n = 1.0` trials over time with the two sample markers (C).

use figure::{Color, Figure, Panel, Series, SeriesStyle};

use crate::figure_style::{EXPERIMENT_COLOR, model_color};

use super::testing_data::{ForceLengthData, Source};
use super::{DataComparison, ModelForceLength, TrialKind};

/// Lighter grey of the Rode et al. points.
const RODE_COLOR: Color = Color::rgb(170, 170, 170);
/// Mid grey of the Scott et al. points.
const SCOTT_COLOR: Color = Color::rgb(115, 115, 115);
/// Length axis of the force-length panels, as the paper's (0.2 – 2.0 `l_o`).
const LENGTH_RANGE: (f64, f64) = (0.2, 2.0);
/// Force axis of every panel, as the paper's (0 – 1.5 `f_o`).
const FORCE_RANGE: (f64, f64) = (0.0, 1.5);

/// The figure (not yet written).
pub(super) fn fig3(
    models: &[ModelForceLength],
    comparisons: &[Option<DataComparison>],
    data: Option<&ForceLengthData>,
) -> Figure {
    let panels = models
        .iter()
        .zip(comparisons)
        .flat_map(|(model, comparison)| {
            let color = model_color(model.model);
            [
                passive_panel(model, comparison.as_ref(), data, color),
                active_panel(model, comparison.as_ref(), data, color),
                time_panel(model, color),
            ]
        })
        .collect();
    Figure::new(
        "Fig 3: isometric force-length, variant HL1997 (passive A, active B, n = 1.0 time series C)",
        3,
        panels,
    )
}

fn rmse_note(value: Option<f64>) -> Vec<String> {
    value
        .map(|r| vec![format!("RMSE {r:.3} fo")])
        .unwrap_or_default()
}

fn passive_panel(
    model: &ModelForceLength,
    comparison: Option<&DataComparison>,
    data: Option<&ForceLengthData>,
    color: Color,
) -> Panel {
    let mut panel = Panel::new(
        format!("{} A: passive force-length", model.model.display_name()),
        "CE length (l_o)",
        "force (f_o)",
    );
    panel.x_range = Some(LENGTH_RANGE);
    panel.y_range = Some(FORCE_RANGE);
    if let Some(data) = data {
        panel.series.push(Series::new(
            "RSHB2009 passive",
            data.passive_pairs(),
            SeriesStyle::Markers,
            RODE_COLOR,
        ));
    }
    panel.series.push(Series::new(
        "passive ramp",
        model.passive.points(),
        SeriesStyle::Line,
        color,
    ));
    panel.annotations = rmse_note(comparison.and_then(|c| c.passive_rmse_fo));
    panel
}

fn active_panel(
    model: &ModelForceLength,
    comparison: Option<&DataComparison>,
    data: Option<&ForceLengthData>,
    color: Color,
) -> Panel {
    let mut panel = Panel::new(
        format!("{} B: active force-length", model.model.display_name()),
        "CE length (l_o)",
        "active force (f_o)",
    );
    panel.x_range = Some(LENGTH_RANGE);
    panel.y_range = Some(FORCE_RANGE);
    if let Some(data) = data {
        let sources = [
            (Source::Rode2009, RODE_COLOR, SeriesStyle::Markers),
            (Source::Scott1996, SCOTT_COLOR, SeriesStyle::Markers),
            (
                Source::RackWestbury1969,
                EXPERIMENT_COLOR,
                SeriesStyle::LineWithMarkers,
            ),
        ];
        for (source, source_color, style) in sources {
            panel.series.push(Series::new(
                source.label(),
                data.active_pairs(Some(source)),
                style,
                source_color,
            ));
        }
        panel.series.push(Series::new(
            "RW1969 5/s",
            data.submaximal.clone(),
            SeriesStyle::Dashed,
            EXPERIMENT_COLOR,
        ));
    }
    panel.series.push(Series::new(
        "maximal",
        model.maximal_pairs(),
        SeriesStyle::LineWithMarkers,
        color,
    ));
    panel.series.push(Series::new(
        "sub-maximal",
        model.submaximal_pairs(),
        SeriesStyle::Dashed,
        color,
    ));
    panel.series.push(Series::new(
        "",
        model.submaximal_pairs(),
        SeriesStyle::Markers,
        color,
    ));
    panel.annotations = rmse_note(comparison.and_then(|c| c.active_rmse_fo));
    panel
}

fn time_panel(model: &ModelForceLength, color: Color) -> Panel {
    let mut panel = Panel::new(
        format!("{} C: n = 1.0 trials", model.model.display_name()),
        "time (s)",
        "force (f_o)",
    );
    panel.y_range = Some(FORCE_RANGE);
    for (i, trace) in model.optimum_traces.iter().enumerate() {
        let (label, style) = match trace.kind {
            TrialKind::Maximal => ("maximal", SeriesStyle::Line),
            _ => ("sub-maximal", SeriesStyle::Dashed),
        };
        panel
            .series
            .push(Series::new(label, trace.force_fo.clone(), style, color));
        panel.series.push(Series::new(
            if i == 0 {
                "samples at 0.25 T, 0.95 T"
            } else {
                ""
            },
            trace.markers.clone(),
            SeriesStyle::Markers,
            EXPERIMENT_COLOR,
        ));
    }
    panel
}

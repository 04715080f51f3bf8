//! PNG snapshots of a bed on its trough: particles as filled circles or polygons at true scale,
//! the walls
//! as thick lines, a title line (plotters bitmap backend, embedded DejaVu font).

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;

use crate::error::DemError;
use crate::frame::WallFrame;
use crate::particles::Particles;
use crate::polygon::MAX_POLYGON_VERTICES;
use crate::walls::{Wall, WorldWall};

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        // The bytes are a valid TTF shipped by the `dejavu` crate.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// The world window \[m\] and image size \[px\] of a snapshot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnapshotView {
    /// Left edge \[m\].
    pub x_min_m: f64,
    /// Right edge \[m\].
    pub x_max_m: f64,
    /// Bottom edge \[m\].
    pub y_min_m: f64,
    /// Image width \[px\]; the height follows from the window's aspect ratio.
    pub width_px: u32,
}

/// One picture: particles at `q` (packed `x, y, θ`), the walls placed by `frame`.
/// The x of every particle is wrapped into `[wrap.0, wrap.0 + wrap.1)` when `wrap` is given (a
/// periodic bed). A line from the centre shows each particle's rotation `θ`.
#[allow(clippy::too_many_arguments)]
pub fn write_snapshot(
    path: &Path,
    view: &SnapshotView,
    y_max_m: f64,
    q: &[f64],
    particles: &Particles,
    walls: &[Wall],
    frame: &WallFrame,
    wrap: Option<(f64, f64)>,
    title: &str,
) -> Result<(), DemError> {
    let bad = |rule: &str| DemError::config("snapshot", rule.to_string());
    let radius_m = &particles.radius_m;
    if q.len() != 3 * radius_m.len() {
        return Err(DemError::Length {
            what: "q",
            got: q.len(),
            expected: 3 * radius_m.len(),
        });
    }
    let (w_m, h_m) = (view.x_max_m - view.x_min_m, y_max_m - view.y_min_m);
    if !(w_m > 0.0 && h_m > 0.0 && w_m.is_finite() && h_m.is_finite()) || view.width_px < 16 {
        return Err(bad(
            "the window must have a positive finite size and >= 16 px",
        ));
    }
    let scale = view.width_px as f64 / w_m;
    let title_px = 28u32;
    let height_px = ((h_m * scale).ceil() as u32).clamp(16, 8192) + title_px;
    register_font();
    let err = |e: &dyn std::fmt::Display| DemError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e.to_string()),
    };
    let root = BitMapBackend::new(path, (view.width_px, height_px)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let px = |x: f64, y: f64| -> (i32, i32) {
        (
            ((x - view.x_min_m) * scale).round() as i32,
            title_px as i32 + ((y_max_m - y) * scale).round() as i32,
        )
    };
    root.draw(&Text::new(
        title.to_string(),
        (8, 4),
        ("sans-serif", 18).into_font().color(&BLACK),
    ))
    .map_err(|e| err(&e))?;
    let wall_style = ShapeStyle::from(&RGBColor(60, 60, 60)).stroke_width(3);
    for w in walls {
        let (a, b) = match w.to_world(frame) {
            WorldWall::Segment { a_m, b_m } => (a_m, b_m),
            WorldWall::Line { point_m, normal } => {
                let t = [-normal[1], normal[0]];
                let l = 4.0 * (w_m + h_m);
                (
                    [point_m[0] - l * t[0], point_m[1] - l * t[1]],
                    [point_m[0] + l * t[0], point_m[1] + l * t[1]],
                )
            }
        };
        root.draw(&PathElement::new(
            vec![px(a[0], a[1]), px(b[0], b[1])],
            wall_style,
        ))
        .map_err(|e| err(&e))?;
    }
    let fill = RGBColor(200, 140, 60).filled();
    let edge = ShapeStyle::from(&RGBColor(90, 60, 20)).stroke_width(1);
    for (k, r) in radius_m.iter().enumerate() {
        let (mut x, y, th) = (q[3 * k], q[3 * k + 1], q[3 * k + 2]);
        if let Some((x0, len)) = wrap {
            x = x0 + (x - x0).rem_euclid(len);
        }
        let c = px(x, y);
        if let Some(polys) = &particles.polygons {
            let mut verts = [[0.0; 2]; MAX_POLYGON_VERTICES];
            let nv = polys[k].place(x, y, th, &mut verts);
            let mut outline: Vec<(i32, i32)> = verts[..nv].iter().map(|v| px(v[0], v[1])).collect();
            root.draw(&Polygon::new(outline.clone(), fill))
                .map_err(|e| err(&e))?;
            outline.push(outline[0]);
            root.draw(&PathElement::new(outline, edge))
                .map_err(|e| err(&e))?;
        } else {
            let rp = ((r * scale).round() as i32).max(1);
            root.draw(&Circle::new(c, rp, fill)).map_err(|e| err(&e))?;
            root.draw(&Circle::new(c, rp, edge)).map_err(|e| err(&e))?;
        }
        let tip = px(x + r * th.cos(), y + r * th.sin());
        root.draw(&PathElement::new(vec![c, tip], edge))
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

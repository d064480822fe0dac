//! Road CSV (DESIGN §4): `# key: value` lines for the road-level fields, then the header
//! `station_m,radius_m,cross_slope,grade,friction_left,friction_right` (+ optional
//! `lane_width_m`; `curvature_per_m` may replace `radius_m`), one row per station. An empty
//! cell means "no sample of that channel here", except `radius_m`, where empty = tangent.
//!
//! Road-level keys: `name`, `design_speed_kmh`, `posted_speed_kmh`, `lane_width_m`,
//! `roughness` (`A` … `H`, or `none` for a smooth road; default B), `roughness_seed`
//! (default 0), `interpolation` (`mq` | `linear`), `shape_parameter_m`. A CSV cannot hold a
//! measured profile: use native JSON for that. Lines starting with `#` after the header are
//! comments; blank lines are skipped.

use super::{AlignmentKind, Loc, RawChannel, RawLaneWidth, RawRoad, RawSample};
use crate::road::error::{RoadError, Warning};
use crate::road::mq::{InterpolationMethod, InterpolationParams};
use crate::road::roughness::RoughnessClass;
use crate::road::spec::{ProfileInput, RoadSpec};

const KNOWN_COLUMNS: &[&str] = &[
    "station_m",
    "radius_m",
    "curvature_per_m",
    "cross_slope",
    "grade",
    "friction_left",
    "friction_right",
    "lane_width_m",
];

fn parse_number(cell: &str, line: usize, col: usize, expected: &str) -> Result<f64, RoadError> {
    cell.parse::<f64>().map_err(|_| {
        RoadError::invalid(
            format!("line {line}, column {col}"),
            expected,
            format!("{cell:?}"),
        )
    })
}

/// Parses road CSV into a validated [`RoadSpec`] and its warnings.
pub fn parse(bytes: &[u8]) -> Result<(RoadSpec, Vec<Warning>), RoadError> {
    let text = std::str::from_utf8(bytes).map_err(|e| RoadError::Syntax {
        location: format!("byte {}", e.valid_up_to()),
        message: "the CSV is not UTF-8 text".into(),
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut warnings = Vec::new();
    let mut name = None;
    let mut design = None;
    let mut posted = None;
    let mut lane_width = RawLaneWidth::Missing;
    let mut class = Some(RoughnessClass::B);
    let mut seed = 0u64;
    let mut interp = InterpolationParams::default();
    let mut header: Option<(usize, Vec<String>)> = None;
    let mut rows: Vec<(usize, Vec<&str>)> = Vec::new();

    for (idx, raw_line) in text.lines().enumerate() {
        let line_no = idx + 1;
        let line = raw_line.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(meta) = line.strip_prefix('#') {
            if header.is_some() {
                continue;
            }
            let Some((key, value)) = meta.split_once(':') else {
                continue;
            };
            let key = key.trim();
            let value = value.trim();
            let loc = format!("line {line_no}, column 1");
            let pos_speed = |v: &str| -> Result<Option<f64>, RoadError> {
                if v.is_empty() || v.eq_ignore_ascii_case("null") {
                    return Ok(None);
                }
                match v.parse::<f64>() {
                    Ok(x) if x.is_finite() && x > 0.0 => Ok(Some(x)),
                    _ => Err(RoadError::invalid(
                        &loc,
                        format!("{key}: a positive speed in km/h"),
                        format!("{v:?}"),
                    )),
                }
            };
            match key {
                "name" => name = Some(value.to_string()),
                "design_speed_kmh" => design = pos_speed(value)?,
                "posted_speed_kmh" => posted = pos_speed(value)?,
                "lane_width_m" => {
                    let v = value.parse::<f64>().map_err(|_| {
                        RoadError::invalid(
                            &loc,
                            "lane_width_m: a lane width in metres",
                            format!("{value:?}"),
                        )
                    })?;
                    lane_width = RawLaneWidth::Constant {
                        value: v,
                        loc: loc.clone(),
                    };
                }
                "roughness" => {
                    class = if ["none", "null", "smooth"]
                        .iter()
                        .any(|n| value.eq_ignore_ascii_case(n))
                    {
                        None
                    } else {
                        Some(RoughnessClass::from_letter(value).ok_or_else(|| {
                            RoadError::invalid(
                                &loc,
                                "roughness: an ISO 8608 class A … H or none",
                                format!("{value:?}"),
                            )
                        })?)
                    }
                }
                "roughness_seed" | "seed" => {
                    seed = value.parse::<u64>().map_err(|_| {
                        RoadError::invalid(
                            &loc,
                            "roughness_seed: a non-negative integer",
                            format!("{value:?}"),
                        )
                    })?
                }
                "interpolation" => {
                    interp.method = if value.eq_ignore_ascii_case("mq") {
                        InterpolationMethod::Mq
                    } else if value.eq_ignore_ascii_case("linear") {
                        InterpolationMethod::Linear
                    } else {
                        return Err(RoadError::invalid(
                            &loc,
                            "interpolation: mq or linear",
                            format!("{value:?}"),
                        ));
                    }
                }
                "shape_parameter_m" => {
                    interp.shape_parameter_m =
                        if value.is_empty() || value.eq_ignore_ascii_case("null") {
                            None
                        } else {
                            match value.parse::<f64>() {
                                Ok(x) if x.is_finite() && x > 0.0 => Some(x),
                                _ => {
                                    return Err(RoadError::invalid(
                                        &loc,
                                        "shape_parameter_m: a positive length in metres or null",
                                        format!("{value:?}"),
                                    ))
                                }
                            }
                        }
                }
                other => warnings.push(Warning::new(
                    loc,
                    format!("unknown road field {other:?}, ignored"),
                )),
            }
            continue;
        }
        match &header {
            None => {
                header = Some((
                    line_no,
                    line.split(',').map(|c| c.trim().to_string()).collect(),
                ));
            }
            Some(_) => rows.push((line_no, raw_line.split(',').map(str::trim).collect())),
        }
    }

    let Some((header_line, columns)) = header else {
        return Err(RoadError::Empty {
            expected: "a header line station_m,radius_m,cross_slope,grade,friction_left,friction_right and one row per station".into(),
        });
    };
    let header_loc = format!("line {header_line} (header)");
    for (i, c) in columns.iter().enumerate() {
        if columns[..i].contains(c) {
            return Err(RoadError::invalid(
                format!("line {header_line}, column {}", i + 1),
                "each column once",
                format!("{c:?} a second time"),
            ));
        }
        if !KNOWN_COLUMNS.contains(&c.as_str()) {
            warnings.push(Warning::new(
                format!("line {header_line}, column {}", i + 1),
                format!("unknown column {c:?}, ignored"),
            ));
        }
    }
    let col = |name: &str| columns.iter().position(|c| c == name);
    let station_col = col("station_m")
        .ok_or_else(|| RoadError::invalid(&header_loc, "a station_m column", columns.join(",")))?;
    let (kind, align_col) = match (col("radius_m"), col("curvature_per_m")) {
        (Some(c), None) => (AlignmentKind::Radius, c),
        (None, Some(c)) => (AlignmentKind::Curvature, c),
        (Some(_), Some(_)) => {
            return Err(RoadError::invalid(
                &header_loc,
                "exactly one of radius_m or curvature_per_m",
                "both",
            ))
        }
        (None, None) => {
            return Err(RoadError::invalid(
                &header_loc,
                "exactly one of radius_m (signed, empty = tangent) or curvature_per_m",
                "neither",
            ))
        }
    };
    if rows.is_empty() {
        return Err(RoadError::Empty {
            expected: format!("rows of data after the header on line {header_line}"),
        });
    }
    let mut channels: Vec<(usize, RawChannel)> = [
        "cross_slope",
        "grade",
        "friction_left",
        "friction_right",
        "lane_width_m",
    ]
    .iter()
    .filter_map(|k| {
        col(k).map(|c| {
            (
                c,
                RawChannel {
                    key: k.to_string(),
                    loc: format!("column {} ({k})", c + 1),
                    samples: Vec::new(),
                },
            )
        })
    })
    .collect();
    let mut align = RawChannel {
        key: columns[align_col].clone(),
        loc: format!("column {} ({})", align_col + 1, columns[align_col]),
        samples: Vec::new(),
    };
    for (line_no, cells) in &rows {
        if cells.len() != columns.len() {
            return Err(RoadError::invalid(
                format!("line {line_no}"),
                format!("{} cells as in the header", columns.len()),
                format!("{}", cells.len()),
            ));
        }
        let station_m = parse_number(
            cells[station_col],
            *line_no,
            station_col + 1,
            "a station in metres",
        )?;
        let cell = cells[align_col];
        let value = if cell.is_empty() {
            if kind == AlignmentKind::Curvature {
                continue;
            }
            None
        } else {
            Some(parse_number(
                cell,
                *line_no,
                align_col + 1,
                "a number (empty radius = tangent)",
            )?)
        };
        align.samples.push(RawSample {
            station_m,
            value,
            loc: Loc::Csv {
                line: *line_no,
                station_col: station_col + 1,
                value_col: align_col + 1,
            },
        });
        for (c, ch) in channels.iter_mut() {
            let cell = cells[*c];
            if cell.is_empty() {
                continue;
            }
            let v = parse_number(cell, *line_no, *c + 1, "a number or an empty cell")?;
            ch.samples.push(RawSample {
                station_m,
                value: Some(v),
                loc: Loc::Csv {
                    line: *line_no,
                    station_col: station_col + 1,
                    value_col: *c + 1,
                },
            });
        }
    }
    let mut take = |key: &str| -> Option<RawChannel> {
        let i = channels.iter().position(|(_, ch)| ch.key == key)?;
        let (_, ch) = channels.remove(i);
        (!ch.samples.is_empty()).then_some(ch)
    };
    let cross_slope = take("cross_slope");
    let grade = take("grade");
    let friction_left = take("friction_left");
    let friction_right = take("friction_right");
    if let Some(ch) = take("lane_width_m") {
        lane_width = RawLaneWidth::Channel(ch);
    }
    let raw = RawRoad {
        name,
        design_speed_kmh: design,
        posted_speed_kmh: posted,
        lane_width,
        alignment: (kind, align),
        cross_slope,
        grade,
        friction_left,
        friction_right,
        profile: match class {
            Some(class) => ProfileInput::Iso8608 { class, seed },
            None => ProfileInput::Smooth,
        },
        interpolation: interp,
        root_loc: header_loc,
        field_word: "column",
        warnings,
    };
    super::validate(raw)
}

//! `roadaudit check FILE [--format table|json]`: parse and validate a road file, print its
//! warnings and the curves found. A rejected file prints the error with the file and the
//! location inside it, and exits with 2.

use std::fmt::Write as _;
use std::path::PathBuf;

use dvres::road::{import, Curve, Direction, Imported};

/// Output format of `roadaudit check`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum CheckFormat {
    /// A human-readable curve table (default).
    #[default]
    Table,
    /// `{name, length_m, roughness, warnings, curves:[…]}` (the report's curve objects).
    Json,
}

/// Arguments of `roadaudit check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Road file: native JSON or CSV (DESIGN §4); the format is detected from the content.
    pub file: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t = CheckFormat::Table)]
    pub format: CheckFormat,
}

/// Runs `roadaudit check`.
pub fn run(args: Args) -> Result<(), super::CliError> {
    let bytes = super::read_file(&args.file)?;
    let content_type = match args.file.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("json") => Some("application/json"),
        Some(e) if e.eq_ignore_ascii_case("csv") => Some("text/csv"),
        _ => None,
    };
    let imported = import(&bytes, content_type)
        .map_err(|e| super::CliError::Input(format!("{}: {e}", args.file.display())))?;
    let text = match args.format {
        CheckFormat::Table => render_table(&imported),
        CheckFormat::Json => render_json(&imported)?,
    };
    super::write_output(None, &text)
}

/// The `--format json` document.
pub fn render_json(imported: &Imported) -> Result<String, super::CliError> {
    let road = &imported.road;
    let doc = serde_json::json!({
        "name": road.name(),
        "length_m": road.length_m(),
        "roughness": road.roughness_description(),
        "warnings": imported.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
        "curves": road.curves(),
    });
    serde_json::to_string_pretty(&doc)
        .map(|mut s| {
            s.push('\n');
            s
        })
        .map_err(|e| super::CliError::Failed(format!("cannot serialise the curve list: {e}")))
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "-".to_string(), |x| format!("{x:.digits$}"))
}

fn row(c: &Curve) -> String {
    format!(
        "{:>3} {:>9.1} {:>9.1} {:<5} {:>8.1} {:>7.3}{} {:>7.1} {:>6.1} {:>6.1} {:>6.1} {:>5.2} {:>5.2} {:>6.3}…{:<6.3} {:>5} {:>2}",
        c.curve_no,
        c.start_station_m,
        c.end_station_m,
        match c.direction {
            Direction::Left => "left",
            Direction::Right => "right",
        },
        c.min_radius_m,
        c.superelevation,
        if c.adverse_superelevation { "!" } else { " " },
        c.arc_length_m,
        c.entry_transition_m,
        c.exit_transition_m,
        c.deflection_deg,
        c.min_friction_left,
        c.min_friction_right,
        c.grade_min,
        c.grade_max,
        opt(c.iri_m_per_km, 2),
        c.iso8608_class.as_deref().unwrap_or("-"),
    )
}

/// The human-readable report.
pub fn render_table(imported: &Imported) -> String {
    let road = &imported.road;
    let mut out = String::new();
    let _ = writeln!(out, "road:       {}", road.name());
    let _ = writeln!(out, "length:     {:.1} m", road.length_m());
    let _ = writeln!(
        out,
        "speeds:     design {} km/h, posted {} km/h",
        opt(road.design_speed_kmh(), 0),
        opt(road.posted_speed_kmh(), 0)
    );
    let _ = writeln!(out, "roughness:  {}", road.roughness_description());
    for w in &imported.warnings {
        let _ = writeln!(out, "warning:    {w}");
    }
    let _ = writeln!(out, "curves:     {}", road.curves().len());
    let _ = writeln!(
        out,
        "{:>3} {:>9} {:>9} {:<5} {:>8} {:>8} {:>7} {:>6} {:>6} {:>6} {:>5} {:>5} {:>13} {:>5} {:>2}",
        "no", "start_m", "end_m", "dir", "R_min_m", "e", "arc_m", "L_in", "L_out", "defl°", "μ_L", "μ_R", "grade", "IRI", "cl"
    );
    for c in road.curves() {
        let _ = writeln!(out, "{}", row(c));
    }
    if road.curves().iter().any(|c| c.adverse_superelevation) {
        let _ = writeln!(
            out,
            "! adverse superelevation (cross slope toward the outside of the curve)"
        );
    }
    out
}

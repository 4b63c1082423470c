//! Where a real variable's value comes from: `--set`, else the project
//! file's `[variables]` (the task's own table, then the project-wide one).
//!
//! A project value is a number, or a number and a unit as a task writes it
//! (`"5 mm/s"`); a unit is converted into the unit of each place the
//! variable stands in (the unit written after it, `v cm/s`, else the
//! language's default unit of the variable's dimension).

use coplan_diagnostics::{Diagnostic, Span};
use coplan_sema::ir::{Dim, RealVariable};
use coplan_syntax::ast::Unit;
use coplan_world::{ProjectValue, ProjectVariables, ValueText};
use serde::Serialize;

use super::codes::UNSET_VARIABLE;

/// A value of a real variable and where it was given.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AssignedValue {
    /// The variable.
    pub name: String,
    /// The number as given.
    pub value: f64,
    /// The unit given with it (`None`: the unit of the place).
    pub unit: Option<String>,
    /// `--set`, or `path/coplan.toml:12`.
    pub source: String,
}

impl AssignedValue {
    /// The number written at a use: in the unit written after the use
    /// (`after` is the text following it), else the dimension's default unit.
    pub(super) fn number_at(&self, dim: Option<Dim>, after: &str) -> f64 {
        let Some(unit) = self.unit.as_deref().and_then(Unit::parse) else {
            return self.value;
        };
        let si = self.value * unit.si_factor;
        match unit_after(after) {
            Some(place) => si / place.si_factor,
            None => si / dim.unwrap_or_else(|| Dim::of_unit(&unit)).default_factor(),
        }
    }
}

/// The unit token directly after a use (`v cm/s`), if any.
fn unit_after(after: &str) -> Option<Unit> {
    let rest = after.trim_start_matches([' ', '\t']);
    let end = rest
        .find(|c: char| !(c.is_alphanumeric() || matches!(c, '/' | '^' | '²' | '°')))
        .unwrap_or(rest.len());
    Unit::parse(&rest[..end])
}

/// The value of `v` from `--set` or the project, or the diagnostic of a
/// project value that is not one.
pub(super) fn resolve(
    v: &RealVariable,
    set: &[(String, f64)],
    project: Option<(&ProjectVariables, Option<&str>)>,
    span: Span,
) -> Option<Result<AssignedValue, Diagnostic>> {
    if let Some((_, value)) = set.iter().rev().find(|(n, _)| *n == v.name) {
        return Some(Ok(AssignedValue {
            name: v.name.clone(),
            value: *value,
            unit: None,
            source: "--set".into(),
        }));
    }
    let (vars, task) = project?;
    let entry = vars.lookup(task, &v.name)?;
    let source = format!("{}:{}", vars.file.display(), entry.line);
    Some(project_value(v, entry, source).map_err(|message| {
        Diagnostic::error(UNSET_VARIABLE.code, span, message).with_help(format!(
            "write a number and a unit as the task would, e.g. `{} = \"5 mm/s\"`",
            v.name
        ))
    }))
}

/// Reads one project entry for `v`; the error message names its place.
fn project_value(
    v: &RealVariable,
    entry: &ProjectValue,
    source: String,
) -> Result<AssignedValue, String> {
    let bad = |why: String| {
        format!(
            "the value of `{}` in {source} cannot be used: {why}",
            v.name
        )
    };
    let (value, unit) = match &entry.value {
        ValueText::Number(x) => (*x, None),
        ValueText::Text(t) => split_value(t).map_err(bad)?,
    };
    if let (Some(u), Some(d)) = (&unit, v.dimension)
        && let Some(parsed) = Unit::parse(u)
        && !d.free
        && !Dim::of_unit(&parsed).same(d)
    {
        return Err(bad(format!(
            "`{u}` is a {}, the task uses `{}` as a {}",
            coplan_sema::types::describe_dim(Dim::of_unit(&parsed)),
            v.name,
            coplan_sema::types::describe_dim(d)
        )));
    }
    Ok(AssignedValue {
        name: v.name.clone(),
        value,
        unit,
        source,
    })
}

/// `"5 cm/s"` → 5 and `cm/s`; `"-2.5"` → −2.5 without a unit.
fn split_value(text: &str) -> Result<(f64, Option<String>), String> {
    let t = text.trim();
    let end = t
        .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E')))
        .unwrap_or(t.len());
    let (number, unit) = t.split_at(end);
    let value: f64 = number
        .parse()
        .ok()
        .filter(|x: &f64| x.is_finite())
        .ok_or_else(|| format!("`{text}` does not start with a finite number"))?;
    let unit = unit.trim();
    if unit.is_empty() {
        return Ok((value, None));
    }
    Unit::parse(unit).ok_or_else(|| format!("`{unit}` is not a unit of the language (mm, cm, m, deg, rad, s, N, Nm, with /s or /s^2)"))?;
    Ok((value, Some(unit.to_string())))
}

/// The `[variables]` for a task: those of `search`, else of the project file
/// found from the task's directory (a broken one is reported by the check).
pub(crate) fn project_of(
    task_path: Option<&std::path::Path>,
    search: &coplan_world::CellSearchPath,
) -> Option<ProjectVariables> {
    if let Some(p) = search.project_variables() {
        return Some(p.clone());
    }
    let dir = task_path?.parent()?;
    let dir = if dir.as_os_str().is_empty() {
        std::path::Path::new(".")
    } else {
        dir
    };
    let found = search.clone().discover_from(dir).ok()?;
    found.project_variables().cloned()
}

/// Says in each real-variable information (`CP1009`) where the variable's
/// value comes from, when the project file gives one.
pub(crate) fn describe_sources(
    diagnostics: &mut [Diagnostic],
    ir: &coplan_sema::TaskIr,
    task_path: Option<&std::path::Path>,
    search: &coplan_world::CellSearchPath,
) {
    if ir.real_variables.is_empty() {
        return;
    }
    let Some(vars) = project_of(task_path, search) else {
        return;
    };
    let stem = task_path
        .and_then(|p| p.file_stem())
        .and_then(|s| s.to_str());
    for v in &ir.real_variables {
        let Some(d) = diagnostics.iter_mut().find(|d| {
            d.code == coplan_sema::codes::REAL_VARIABLE.code && Some(&d.span) == v.uses.first()
        }) else {
            continue;
        };
        let value = match resolve(v, &[], Some((&vars, stem)), d.span) {
            Some(Ok(value)) => value,
            Some(Err(bad)) => {
                d.help = vec![bad.message];
                continue;
            }
            None => continue,
        };
        let unit = value
            .unit
            .as_deref()
            .map_or(String::new(), |u| format!(" {u}"));
        d.message = format!("{}, {}{unit} from {}", d.message, value.value, value.source);
        d.notes.push(format!(
            "value: {}{unit}, from {}",
            value.value, value.source
        ));
        d.help = vec![format!(
            "`coplanc build --set {}=…` overrides the project's value",
            v.name
        )];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_and_units() {
        assert_eq!(split_value("5 cm/s"), Ok((5.0, Some("cm/s".into()))));
        assert_eq!(split_value(" -2.5 "), Ok((-2.5, None)));
        assert_eq!(split_value("1e3mm"), Ok((1000.0, Some("mm".into()))));
        assert!(split_value("fast").unwrap_err().contains("finite number"));
        assert!(split_value("5 furlong").unwrap_err().contains("not a unit"));
        let v = AssignedValue {
            name: "v".into(),
            value: 5.0,
            unit: Some("cm/s".into()),
            source: "coplan.toml:3".into(),
        };
        let speed = Dim::of_unit(&Unit::parse("mm/s").unwrap());
        assert!((v.number_at(Some(speed), " AND") - 50.0).abs() < 1e-9);
        assert!((v.number_at(Some(speed), " cm/s AND") - 5.0).abs() < 1e-9);
        assert!((v.number_at(Some(speed), " m/s") - 0.05).abs() < 1e-12);
    }
}

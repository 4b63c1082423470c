//! The `[variables]` table of a project file (`coplan.toml`): values for the
//! real variables of its tasks, given once per project.
//!
//! ```toml
//! [variables]
//! v = "5 mm/s"            # every task of the project
//! F = 10                  # a bare number: the unit the task gives the place
//!
//! [variables.lackieren]   # only the task `lackieren.coplan`
//! abstand = "200 mm"
//! ```
//!
//! A value is a number or a string of a number and a unit as a task writes
//! it; this file keeps the text and its place, the driver reads the unit.
//! A task's own table comes before the project-wide one.

use std::path::PathBuf;

use toml::de::{DeTable, DeValue};

use crate::cell::{CellError, CellErrorKind};

/// What a `[variables]` entry gives.
#[derive(Clone, Debug, PartialEq)]
pub enum ValueText {
    /// A TOML number: taken in the unit the task gives the place.
    Number(f64),
    /// A string such as `"5 mm/s"` or `"-2.5"`.
    Text(String),
}

/// One entry of a project's `[variables]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct ProjectValue {
    /// The variable's name.
    pub name: String,
    /// The task file stem of a per-task table (`[variables.lackieren]`).
    pub task: Option<String>,
    /// The value as written.
    pub value: ValueText,
    /// 1-based line of the value in the project file.
    pub line: usize,
    /// 1-based column of the value.
    pub column: usize,
}

/// The `[variables]` of one project file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ProjectVariables {
    /// The project file.
    pub file: PathBuf,
    /// Its entries, in file order.
    pub entries: Vec<ProjectValue>,
}

impl ProjectVariables {
    /// The value of `name` for the task whose file stem is `task`: its own
    /// table first, then the project-wide one.
    pub fn lookup(&self, task: Option<&str>, name: &str) -> Option<&ProjectValue> {
        let own = task.and_then(|t| {
            self.entries
                .iter()
                .find(|e| e.name == name && e.task.as_deref() == Some(t))
        });
        own.or_else(|| {
            self.entries
                .iter()
                .find(|e| e.name == name && e.task.is_none())
        })
    }

    /// Reads the `[variables]` table of a project file's text (`None`
    /// without one); `label` names the file in errors.
    pub fn parse(file: PathBuf, text: &str) -> Result<Option<Self>, CellError> {
        let label = file.display().to_string();
        let root = DeTable::parse(text).map_err(|e| {
            let span = e.span().unwrap_or(0..0);
            invalid(&label, text, span.start, "variables", e.message())
        })?;
        let Some(table) = root.get_ref().get("variables") else {
            return Ok(None);
        };
        let DeValue::Table(table) = table.get_ref() else {
            let at = table.span().start;
            return Err(invalid(
                &label,
                text,
                at,
                "variables",
                "`variables` must be a table",
            ));
        };
        let mut entries = Vec::new();
        for (key, value) in table {
            let name = key.get_ref().to_string();
            if let DeValue::Table(inner) = value.get_ref() {
                for (k, v) in inner {
                    let field = format!("variables.{name}.{}", k.get_ref());
                    let entry = entry(&label, text, &field, k.get_ref(), v)?;
                    entries.push(ProjectValue {
                        task: Some(name.clone()),
                        ..entry
                    });
                }
            } else {
                entries.push(entry(
                    &label,
                    text,
                    &format!("variables.{name}"),
                    &name,
                    value,
                )?);
            }
        }
        entries.sort_by_key(|e| (e.line, e.column));
        Ok(Some(ProjectVariables { file, entries }))
    }
}

/// One `name = value` of the table.
fn entry(
    label: &str,
    text: &str,
    field: &str,
    name: &str,
    value: &toml::Spanned<DeValue<'_>>,
) -> Result<ProjectValue, CellError> {
    let at = value.span().start;
    let number = match value.get_ref() {
        DeValue::String(s) => Some(ValueText::Text(s.to_string())),
        DeValue::Integer(i) => i64::from_str_radix(&i.as_str().replace('_', ""), i.radix())
            .ok()
            .map(|n| ValueText::Number(n as f64)),
        DeValue::Float(f) => f
            .as_str()
            .replace('_', "")
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .map(ValueText::Number),
        _ => None,
    };
    let Some(value) = number else {
        return Err(invalid(
            label,
            text,
            at,
            field,
            &format!(
                "the value of `{name}` must be a finite number or a string such as \"5 mm/s\""
            ),
        ));
    };
    let (line, column) = line_col(text, at);
    Ok(ProjectValue {
        name: name.to_owned(),
        task: None,
        value,
        line,
        column,
    })
}

fn invalid(label: &str, text: &str, at: usize, field: &str, message: &str) -> CellError {
    let (line, column) = line_col(text, at);
    CellError::Invalid {
        file: label.to_owned(),
        line,
        column,
        field: field.to_owned(),
        kind: CellErrorKind::BadValue,
        message: message.to_owned(),
    }
}

/// 1-based line and column of a byte offset.
fn line_col(text: &str, at: usize) -> (usize, usize) {
    let before = text.get(..at).unwrap_or("");
    let line = before.matches('\n').count() + 1;
    let column = before
        .rsplit('\n')
        .next()
        .map_or(1, |s| s.chars().count() + 1);
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Option<ProjectVariables>, CellError> {
        ProjectVariables::parse(PathBuf::from("p/coplan.toml"), text)
    }

    #[test]
    fn project_and_task_values_with_their_lines() {
        let text = "[cells]\npath = []\n[variables]\nv = \"5 cm/s\"\nF = 10\n\n[variables.lackieren]\nv = 2.5\n";
        let vars = parse(text).unwrap().unwrap();
        let v = vars.lookup(None, "v").unwrap();
        assert_eq!(v.value, ValueText::Text("5 cm/s".into()));
        assert_eq!((v.line, v.column), (4, 5));
        let own = vars.lookup(Some("lackieren"), "v").unwrap();
        assert_eq!((own.value.clone(), own.line), (ValueText::Number(2.5), 8));
        assert_eq!(
            vars.lookup(Some("lackieren"), "F").unwrap().value,
            ValueText::Number(10.0)
        );
        assert!(vars.lookup(None, "w").is_none());
        assert_eq!(parse("[cells]\npath = []\n").unwrap(), None);
    }

    #[test]
    fn bad_values_name_the_file_and_line() {
        let err = parse("[variables]\nv = 1\nF = true\n").unwrap_err();
        let CellError::Invalid {
            file, line, field, ..
        } = &err
        else {
            panic!("{err:?}");
        };
        assert_eq!(
            (file.as_str(), *line, field.as_str()),
            ("p/coplan.toml", 3, "variables.F")
        );
        assert!(err.to_string().contains("finite number"), "{err}");
        let broken = parse("[variables]\nv = \n").unwrap_err();
        assert!(
            matches!(broken, CellError::Invalid { line: 2, .. }),
            "{broken:?}"
        );
        let not_table = parse("variables = 3\n").unwrap_err();
        assert!(
            matches!(not_table, CellError::Invalid { line: 1, .. }),
            "{not_table:?}"
        );
    }
}

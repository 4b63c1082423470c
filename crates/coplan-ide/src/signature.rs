//! Signature help inside the call of a built-in selector or function
//! (`TORQUE(`, `DIST(a, `, `SIN(`): its parameters from the vocabulary table
//! ([`coplan_syntax::builtins`]) and the one the cursor is in, found by
//! counting the commas at the cursor's nesting level of the line, so that
//! an unfinished call has its help too.

use coplan_syntax::builtins::{self, Argument, Builtin};

use super::Document;

/// One parameter of a signature.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Parameter {
    /// Its byte range in [`SignatureHelp::label`].
    pub range: (usize, usize),
    /// What it takes.
    pub doc: String,
}

/// The signature of the call around the cursor.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SignatureHelp {
    /// `TORQUE(RX | RY | RZ) → Real, Nm`.
    pub label: String,
    /// The built-in's documentation.
    pub doc: String,
    /// Its parameters.
    pub parameters: Vec<Parameter>,
    /// The parameter the cursor is in (0-based, at most the last one).
    pub active_parameter: usize,
}

/// The signature help at `offset`: `None` outside the parentheses of a
/// built-in that takes arguments (and in a comment).
pub fn signature_help(doc: &Document, offset: usize) -> Option<SignatureHelp> {
    let offset = doc.clamp(offset);
    let text = doc.text();
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let before = &text[line_start..offset];
    if before.contains('#') {
        return None;
    }
    let (open, commas) = open_call(before)?;
    let builtin = builtins::builtin_named(callee(&before[..open])?)?;
    let (label, parameters) = signature(builtin)?;
    let active_parameter = commas.min(parameters.len() - 1);
    Some(SignatureHelp {
        label,
        doc: builtin.doc.to_string(),
        parameters,
        active_parameter,
    })
}

/// The offset of the innermost unclosed `(` in `before` and the number of
/// commas after it at its level.
fn open_call(before: &str) -> Option<(usize, usize)> {
    let mut depth = 0usize;
    let mut commas = 0;
    for (i, c) in before.char_indices().rev() {
        match c {
            ')' | ']' => depth += 1,
            '(' | '[' if depth == 0 => return (c == '(').then_some((i, commas)),
            '(' | '[' => depth -= 1,
            ',' if depth == 0 => commas += 1,
            _ => {}
        }
    }
    None
}

/// The name directly before an opening parenthesis (`TZ` of `Rel.TZ(`).
fn callee(before_paren: &str) -> Option<&str> {
    let trimmed = before_paren.trim_end();
    let start = trimmed
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_alphanumeric() || *c == '_')
        .last()?
        .0;
    Some(&trimmed[start..])
}

/// The label and parameters of a built-in that takes arguments.
fn signature(b: &Builtin) -> Option<(String, Vec<Parameter>)> {
    let params: Vec<(String, String)> = match b.argument {
        Argument::None => return None,
        Argument::Time => vec![(
            "t | 0 | 1".into(),
            "the formal time: `t` (the default), `0` (start) or `1` (end)".into(),
        )],
        Argument::Dof { dofs, optional } => {
            let names: Vec<&str> = dofs.iter().map(|d| d.as_str()).collect();
            let doc = if optional {
                "a degree of freedom of the relation's frame; without it, the origin"
            } else {
                "a degree of freedom of the relation's frame"
            };
            let label = names.join(" | ");
            let label = if optional {
                format!("[{label}]")
            } else {
                label
            };
            vec![(label, doc.into())]
        }
        Argument::Components => vec![
            (
                "a".into(),
                "a frame component: point, vector, axis or plane".into(),
            ),
            (
                "b".into(),
                "a frame component: point, vector, axis or plane".into(),
            ),
        ],
        Argument::PureNumber => vec![("x".into(), "a pure number".into())],
        Argument::Angle => vec![(
            "angle".into(),
            "an angle; a unitless argument is radians".into(),
        )],
        Argument::Real => vec![("x".into(), "a real of any dimension".into())],
    };
    let mut label = format!("{}(", b.name);
    let mut parameters = Vec::new();
    for (i, (text, doc)) in params.into_iter().enumerate() {
        if i > 0 {
            label.push_str(", ");
        }
        let start = label.len();
        label.push_str(&text);
        parameters.push(Parameter {
            range: (start, label.len()),
            doc,
        });
    }
    label.push_str(&format!(") → {}", b.signature));
    Some((label, parameters))
}

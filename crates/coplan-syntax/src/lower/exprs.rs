//! Lowering of expressions: chains, numbers, vectors, calls and members.

use coplan_diagnostics::{Diagnostic, Span};
use tree_sitter::Node;

use super::*;
use crate::codes;

impl<'t> Lowerer<'_, 't> {
    /// `child` lowered, or a missing expression at the end of `node`.
    pub(super) fn expr_or_missing(&mut self, node: Node<'t>, child: Option<Node<'t>>) -> Expr {
        match child {
            Some(n) => self.expr(n),
            None => Expr {
                kind: ExprKind::Missing,
                span: Span::empty(node.end_byte()),
            },
        }
    }

    pub fn expr(&mut self, node: Node<'t>) -> Expr {
        if self.too_deep(node, Nested::Expression) {
            return Expr {
                kind: ExprKind::Missing,
                span: span(node),
            };
        }
        self.depth += 1;
        let kind = self.expr_kind(node);
        self.depth -= 1;
        Expr {
            kind,
            span: span(node),
        }
    }

    /// The binary nodes of kind `kind` down the left operands from `node`,
    /// top first, each with its operator and right operand; and the left
    /// operand at the bottom. A flat chain is one spine, walked without
    /// recursion.
    #[allow(clippy::type_complexity)]
    pub(super) fn spine(
        &mut self,
        node: Node<'t>,
        kind: u16,
    ) -> (
        Option<Node<'t>>,
        Vec<(Node<'t>, Option<Node<'t>>, Option<Node<'t>>)>,
    ) {
        let mut spine = Vec::new();
        let mut left = Some(node);
        while let Some(n) = left.filter(|n| n.kind_id() == kind) {
            let [l, operator, right] = match self.at(n, 3, [0, 1, 2]) {
                Some(children) => children,
                None => self.find_fields(n, [fields().left, fields().operator, fields().right]),
            };
            spine.push((n, operator, right));
            left = l;
        }
        (left, spine)
    }

    /// `a op b op c …`: one chain for the left spine of binary expressions.
    ///
    /// A cross product counts a level of nesting for the operands: its
    /// canonical spelling `CROSS(a, b)` nests (`a × b × c` is formatted
    /// `CROSS(CROSS(a, b), c)`), and a formatted file must not nest deeper
    /// than the file it came from.
    pub(super) fn binary_chain(&mut self, node: Node<'t>) -> ExprKind {
        let (left, spine) = self.spine(node, kinds().binary_expression);
        let crosses = spine
            .iter()
            .filter(|s| s.1.is_some_and(|o| self.text(o) == "×"))
            .count();
        self.depth += crosses;
        let kind = self.binary_operands(node, left, &spine);
        self.depth -= crosses;
        kind
    }

    #[allow(clippy::type_complexity)]
    pub(super) fn binary_operands(
        &mut self,
        node: Node<'t>,
        left: Option<Node<'t>>,
        spine: &[(Node<'t>, Option<Node<'t>>, Option<Node<'t>>)],
    ) -> ExprKind {
        let bottom = spine.last().map_or(node, |s| s.0);
        let first = self.expr_or_missing(bottom, left);
        let (first, mut rest) = split_chain(first);
        rest.reserve(spine.len());
        for &(n, operator, right) in spine.iter().rev() {
            let op = match operator.map(|o| self.text(o)) {
                Some("+") => BinaryOp::Add,
                Some("-") => BinaryOp::Sub,
                Some("/") => BinaryOp::Div,
                Some("×") => BinaryOp::Cross,
                _ => BinaryOp::Mul,
            };
            let right = self.expr_or_missing(n, right);
            rest.push(BinaryStep {
                op,
                right,
                span: span(n),
            });
        }
        ExprKind::Binary { first, rest }
    }

    /// One level of an expression. Every kind is lowered by a function of
    /// its own, so that the functions on the recursive path keep few locals:
    /// a level then costs little stack, even in a debug build.
    pub(super) fn expr_kind(&mut self, node: Node<'t>) -> ExprKind {
        let k = kinds();
        let id = node.kind_id();
        if id == k.number_literal {
            self.number(node)
        } else if id == k.pi_literal {
            ExprKind::Pi
        } else if id == k.identifier {
            match self.ident(Some(node)) {
                Some(i) => ExprKind::Name(i),
                None => ExprKind::Missing,
            }
        } else if id == k.vector_literal {
            self.vector(node)
        } else if id == k.parenthesized_expression {
            self.paren_expr(node)
        } else if id == k.unary_expression {
            self.unary(node)
        } else if id == k.binary_expression {
            self.binary_chain(node)
        } else if id == k.call_expression {
            self.call(node)
        } else if id == k.member_expression {
            self.member(node)
        } else {
            ExprKind::Missing
        }
    }

    pub(super) fn number(&mut self, node: Node<'t>) -> ExprKind {
        // Without a unit the literal is its number (no child to look up).
        let [number, unit] = match node.child_count() {
            1 if self.fast && !node.has_error() => [Some(node), None],
            _ => match self.at(node, 2, [0, 1]).filter(|c| Self::is_unit(c[1])) {
                Some(children) => children,
                None => self.find_fields(node, [fields().value, fields().unit]),
            },
        };
        let text = number.map_or("", |n| self.text(n));
        let value = match text.parse::<f64>() {
            Ok(v) if v.is_finite() => v,
            _ => {
                if !text.is_empty() {
                    self.diagnostics.push(
                        Diagnostic::error(
                            codes::NUMBER_OUT_OF_RANGE.code,
                            span(node),
                            format!("number `{text}` is out of range"),
                        )
                        .with_help("numbers must be finite 64-bit floating-point values"),
                    );
                }
                0.0
            }
        };
        ExprKind::Number {
            value,
            unit: self.unit(unit),
        }
    }

    pub(super) fn vector(&mut self, node: Node<'t>) -> ExprKind {
        let elements = self.exprs(node, fields().element);
        if elements.len() != 3 && !node.has_error() {
            self.vector_arity(node, elements.len());
        }
        ExprKind::Vector(elements)
    }

    pub(super) fn vector_arity(&mut self, node: Node<'t>, count: usize) {
        self.diagnostics.push(
            Diagnostic::error(codes::VECTOR_ARITY.code, span(node), format!("a vector has three components, this one has {count}"))
                .with_help("write `(x, y, z)`; a pose `(TX, TY, TZ, RX, RY, RZ)` is a constraint of its own, not a value"),
        );
    }

    pub(super) fn paren_expr(&mut self, node: Node<'t>) -> ExprKind {
        let body = match self.at(node, 3, [1]) {
            Some([body]) => body,
            None => self.find_field(node, fields().body),
        };
        ExprKind::Paren(Box::new(self.expr_or_missing(node, body)))
    }

    pub(super) fn unary(&mut self, node: Node<'t>) -> ExprKind {
        let [operator, operand] = match self.at(node, 2, [0, 1]) {
            Some(children) => children,
            None => self.find_fields(node, [fields().operator, fields().operand]),
        };
        let op = match operator.map(|o| self.text(o)) {
            Some("+") => UnaryOp::Plus,
            _ => UnaryOp::Neg,
        };
        ExprKind::Unary {
            op,
            operand: Box::new(self.expr_or_missing(node, operand)),
        }
    }

    pub(super) fn member(&mut self, node: Node<'t>) -> ExprKind {
        let [object, member] = self.member_parts(node);
        match (self.ident(object), self.ident(member)) {
            (Some(object), Some(member)) => ExprKind::Member { object, member },
            _ => ExprKind::Missing,
        }
    }

    /// `object . member`.
    pub(super) fn member_parts(&mut self, node: Node<'t>) -> [Option<Node<'t>>; 2] {
        match self.at(node, 3, [0, 2]) {
            Some(parts) => parts,
            None => self.find_fields(node, [fields().object, fields().member]),
        }
    }

    pub(super) fn call(&mut self, node: Node<'t>) -> ExprKind {
        let Some((qualifier, function, arguments)) = self.call_parts(node) else {
            return ExprKind::Missing;
        };
        let args = match arguments {
            Some(list) => self.exprs(list, fields().argument),
            None => Vec::new(),
        };
        call_kind(qualifier, function, args, span(node))
    }

    /// The qualifier, function name and argument list of a call.
    #[allow(clippy::type_complexity)]
    pub(super) fn call_parts(
        &mut self,
        node: Node<'t>,
    ) -> Option<(Option<Ident>, Ident, Option<Node<'t>>)> {
        let [function_node, arguments] = match self.at(node, 2, [0, 1]) {
            Some(children) => children,
            None => self.find_fields(node, [fields().function, fields().arguments]),
        };
        let function_node = function_node?;
        let (qualifier, function) = if function_node.kind_id() == kinds().member_expression {
            let [object, member] = self.member_parts(function_node);
            (self.ident(object), self.ident(member))
        } else {
            (None, self.ident(Some(function_node)))
        };
        Some((qualifier, function?, arguments))
    }
}

/// A call of `function` (at `span`): canonical function names, and
/// `CROSS(a, b)` as the step `× b` after `a` (continuing `a` when it is a
/// chain, as `a × b` does).
pub(super) fn call_kind(
    qualifier: Option<Ident>,
    mut function: Ident,
    mut args: Vec<Expr>,
    span: Span,
) -> ExprKind {
    if qualifier.is_none() {
        let canonical = canonical_function(&function.text);
        if canonical != function.text {
            function.text = canonical.to_string();
        }
        if function.text == "CROSS" && args.len() == 2 {
            let right = args.pop();
            let left = args.pop();
            if let (Some(left), Some(right)) = (left, right) {
                let (first, mut rest) = split_chain(left);
                rest.push(BinaryStep {
                    op: BinaryOp::Cross,
                    right,
                    span,
                });
                return ExprKind::Binary { first, rest };
            }
        }
    }
    ExprKind::Call {
        qualifier,
        function,
        args,
    }
}

/// The blanks between tokens (the grammar's extras other than comments).
pub(super) fn is_blank(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | b'\r' | b'\x0b' | b'\x0c')
}

/// Length of the `number` token at the start of `s` (the grammar's
/// `(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?`), if there is one.
pub(super) fn number_length(s: &[u8]) -> Option<usize> {
    let digits = |from: usize| s[from..].iter().take_while(|b| b.is_ascii_digit()).count();
    let mut i = digits(0);
    if s.get(i) == Some(&b'.') {
        let fraction = digits(i + 1);
        if i == 0 && fraction == 0 {
            return None;
        }
        i += 1 + fraction;
    } else if i == 0 {
        return None;
    }
    if matches!(s.get(i), Some(b'e' | b'E')) {
        let mut j = i + 1;
        if matches!(s.get(j), Some(b'+' | b'-')) {
            j += 1;
        }
        let exponent = digits(j);
        if exponent > 0 {
            i = j + exponent;
        }
    }
    Some(i)
}

/// One element of a numeric pose: `part` is the text between two commas (or
/// a parenthesis and a comma), starting at byte `offset`. A number, or `-`/`+`
/// and a number, with blanks around; `None` for anything else.
pub(super) fn numeric_element(part: &str, offset: usize) -> Option<Expr> {
    let bytes = part.as_bytes();
    let lead = bytes.iter().take_while(|b| is_blank(**b)).count();
    let trail = bytes.iter().rev().take_while(|b| is_blank(**b)).count();
    if lead + trail >= bytes.len() {
        return None;
    }
    let token = &bytes[lead..bytes.len() - trail];
    let (op, number_start) = match token[0] {
        b'-' | b'+' => {
            let blanks = token[1..].iter().take_while(|b| is_blank(**b)).count();
            (Some(token[0]), 1 + blanks)
        }
        _ => (None, 0),
    };
    let number = &token[number_start..];
    if number_length(number)? != number.len() {
        return None;
    }
    let number_text = std::str::from_utf8(number).ok()?;
    let value = number_text.parse::<f64>().ok().filter(|v| v.is_finite())?;
    let token_start = offset + lead;
    let number_span = Span::new(token_start + number_start, token_start + token.len());
    let literal = Expr {
        kind: ExprKind::Number { value, unit: None },
        span: number_span,
    };
    Some(match op {
        None => literal,
        Some(op) => Expr {
            kind: ExprKind::Unary {
                op: if op == b'+' {
                    UnaryOp::Plus
                } else {
                    UnaryOp::Neg
                },
                operand: Box::new(literal),
            },
            span: Span::new(token_start, token_start + token.len()),
        },
    })
}

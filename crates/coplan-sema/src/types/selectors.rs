//! Typing of names, members, vectors and signs: DOF selectors, frame
//! components, real-time selectors without arguments, real variables.

use coplan_diagnostics::Span;

use super::*;
use crate::names::NameKind;

impl Checker<'_> {
    /// Lowers and types an expression (bottom-up). Call [`settle`](Self::settle) afterwards.
    pub(crate) fn expr(&mut self, e: &ast::Expr, place: Place) -> Expr {
        let span = e.span;
        match &e.kind {
            A::Number { value, unit } => match unit {
                Some(u) => Expr::new(
                    ExprKind::Number {
                        written: *value,
                        value_si: value * u.unit.si_factor,
                    },
                    real(Dim::of_unit(&u.unit)),
                    span,
                ),
                None => Expr::new(
                    ExprKind::Number {
                        written: *value,
                        value_si: *value,
                    },
                    real(Dim::FREE),
                    span,
                ),
            },
            A::Pi => Expr::new(
                ExprKind::Number {
                    written: std::f64::consts::PI,
                    value_si: std::f64::consts::PI,
                },
                real(Dim::NONE),
                span,
            ),
            A::Name(id) => self.name_expr(id, place),
            A::Vector(elems) => self.vector(elems, place, span),
            A::Paren(inner) => {
                let mut x = self.expr(inner, place);
                x.span = span;
                x
            }
            A::Unary { op, operand } => {
                let x = self.expr(operand, place);
                self.unary(*op, x, span)
            }
            A::Binary { first, rest } => self.chain(first, rest, place, span),
            A::Call {
                qualifier,
                function,
                args,
            } => self.call(qualifier.as_ref(), function, args, place, span),
            A::Member { object, member } => self.member(object, member, place, span),
            A::Missing => Expr::error(span),
        }
    }

    pub(super) fn vector(&mut self, elems: &[ast::Expr], place: Place, span: Span) -> Expr {
        let items = elems.iter().map(|el| self.expr(el, place)).collect();
        self.vector_type(items, span)
    }

    pub(super) fn vector_type(&mut self, items: Vec<Expr>, span: Span) -> Expr {
        let mut dim = Dim::FREE;
        let mut ok = true;
        for x in &items {
            match x.ty {
                Type::Real(d) => match unify(dim, d) {
                    Some(u) => dim = u,
                    None => {
                        self.emit(
                            diag(
                                &codes::DIMENSION_MISMATCH,
                                x.span,
                                format!(
                                    "vector components of different dimensions ({} and {})",
                                    describe_dim(dim),
                                    describe_dim(d)
                                ),
                            )
                            .with_help(format!(
                                "the components of a vector are of one kind: here {}",
                                what_fits(dim)
                            )),
                        );
                        ok = false;
                    }
                },
                Type::Error => ok = false,
                t => {
                    self.type_mismatch(x.span, "a vector component", "a real", t);
                    ok = false;
                }
            }
        }
        if items.len() != 3 || !ok {
            return Expr::new(ExprKind::VectorLiteral(items), Type::Error, span);
        }
        Expr::new(ExprKind::VectorLiteral(items), Type::Vector(dim), span)
    }

    pub(super) fn unary(&mut self, op: UnaryOp, x: Expr, span: Span) -> Expr {
        match (op, x.ty) {
            (_, Type::Error) => Expr::error(span),
            (UnaryOp::Plus, _) => x,
            (UnaryOp::Neg, Type::Real(_) | Type::Vector(_)) => {
                let ty = x.ty;
                Expr::new(ExprKind::Neg(Box::new(x)), ty, span)
            }
            (UnaryOp::Neg, Type::Point) => {
                Expr::new(ExprKind::Neg(Box::new(x)), Type::Vector(Dim::LENGTH), span)
            }
            (UnaryOp::Neg, t) => {
                self.type_mismatch(span, "`-`", "a real or a vector", t);
                Expr::error(span)
            }
        }
    }

    pub(super) fn type_mismatch(&mut self, span: Span, what: &str, expected: &str, found: Type) {
        let help = match found {
            Type::Axis | Type::Plane => {
                format!("{what} takes {expected}; measure axes and planes with `DIST` or `ANGLE`")
            }
            Type::Point | Type::Vector(_) => format!(
                "{what} takes {expected}; a component of a vector is a dot product (`Z_VECTOR * (0, 0, 1)`), a distance of points is `DIST`"
            ),
            _ => format!("{what} takes {expected}"),
        };
        self.emit(
            diag(
                &codes::TYPE_MISMATCH,
                span,
                format!("{what} needs {expected}, found {}", describe_type(found)),
            )
            .with_help(help),
        );
    }

    pub(super) fn name_expr(&mut self, id: &ast::Ident, place: Place) -> Expr {
        let span = id.span;
        let name = id.text.as_str();
        if name == "t" {
            return Expr::new(ExprKind::Time, real(Dim::NONE), span);
        }
        if let Some(dof) = Dof::parse(name) {
            self.unqualified(place, span, name);
            return Expr::new(
                ExprKind::Dof {
                    qualifier: None,
                    dof,
                    at: At::Always,
                },
                real(dof_dim(dof)),
                span,
            );
        }
        if let Some(c) = component(name) {
            self.unqualified(place, span, name);
            return Expr::new(
                ExprKind::Component {
                    qualifier: None,
                    component: c,
                },
                component_type(c),
                span,
            );
        }
        match builtin(name).map(|b| b.kind) {
            Some(BuiltinKind::RealTime(kind)) => {
                if kind != RealTimeKind::Duration {
                    self.unqualified(place, span, name);
                }
                return Expr::new(
                    ExprKind::RealTime { kind, dof: None },
                    real(real_time_dim(kind, None)),
                    span,
                );
            }
            Some(BuiltinKind::Sensor(_)) => {
                self.emit(
                    diag(
                        &codes::WRONG_ARGUMENT_COUNT,
                        span,
                        format!("`{name}` needs a DOF argument"),
                    )
                    .with_help(format!("write `{name}(TZ)` or similar")),
                );
                return Expr::error(span);
            }
            _ => {}
        }
        if self.frame_names.contains_key(name) || self.relation_names.contains_key(name) {
            let what = if self.relation_names.contains_key(name) {
                "relation"
            } else {
                "frame"
            };
            self.emit(
                diag(
                    &codes::SELECTOR_AS_VALUE,
                    span,
                    format!("{what} `{name}` is used as a value"),
                )
                .with_help(format!(
                    "select a component: `{name}.ORIGIN`, `{name}.Z_AXIS`, `{name}.TZ(t)`, …"
                )),
            );
            return Expr::error(span);
        }
        let selector_like = name.len() >= 2
            && name
                .chars()
                .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_');
        if selector_like && let Some(s) = did_you_mean(name, builtin_names(is_selector)) {
            self.emit(
                diag(
                    &codes::UNKNOWN_SELECTOR,
                    span,
                    format!("unknown selector `{name}`"),
                )
                .with_help(format!("did you mean the selector `{s}`?"))
                .with_suggestion(format!("replace with `{s}`"), span, s)
                .with_note("an upper-case name close to a selector is taken as a misspelt selector; real variables are written in lower case"),
            );
            return Expr::error(span);
        }
        self.use_variable(name, span);
        Expr::new(ExprKind::Variable(name.to_string()), real(Dim::FREE), span)
    }

    pub(super) fn unqualified(&mut self, place: Place, span: Span, name: &str) {
        if place == Place::Global {
            self.emit(
                diag(
                    &codes::UNQUALIFIED_IN_GLOBAL,
                    span,
                    format!("`{name}` in the global constraint does not say which relation it belongs to"),
                )
                .with_help(format!("qualify it: `<relation>.{name}`")),
            );
        }
    }

    pub(super) fn qualifier(&mut self, q: &ast::Ident) -> Option<Qualifier> {
        if let Some(&r) = self.relation_names.get(&q.text) {
            return Some(Qualifier::Relation(r));
        }
        if let Some(&f) = self.frame_names.get(&q.text) {
            return Some(Qualifier::Frame(f));
        }
        if Self::is_world_name(&q.text) {
            let f = self.world_frame(q.span, &q.text);
            return Some(Qualifier::Frame(f));
        }
        let declared = self.declared();
        if declared.is(&q.text, NameKind::Relation) {
            // An edge dropped for an error reported at it.
            return None;
        }
        if let Some((kind, at)) = declared.other_kind(&q.text, NameKind::Frame) {
            let d = self
                .wrong_kind(q, kind, at, "a frame or a relation")
                .with_help(
                    "a selector is qualified by a frame or a relation (`Block.TZ`, `Transport.TZ`)",
                );
            self.emit(d);
            return None;
        }
        let mut d = diag(
            &codes::UNDEFINED_FRAME,
            q.span,
            format!("`{}` is neither a frame nor a relation", q.text),
        );
        let mut names: Vec<String> = self.frame_names.keys().cloned().collect();
        names.extend(self.relation_names.keys().cloned());
        names.sort();
        match did_you_mean(&q.text, names.iter().map(String::as_str)) {
            Some(s) => {
                d = d.with_help(format!("did you mean `{s}`?")).with_suggestion(
                    format!("replace with `{s}`"),
                    q.span,
                    s,
                );
            }
            None => {
                d = d.with_help(
                    "a selector is qualified by a declared frame or a relation of the graph",
                );
            }
        }
        self.emit(d);
        None
    }

    /// A qualified DOF selector is meaningful in the global constraint, in
    /// termination conditions, and inside its own relation.
    pub(super) fn check_qualified_dof(
        &mut self,
        q: Qualifier,
        place: Place,
        span: Span,
        text: &str,
    ) {
        if let Place::Relation(r) = place
            && q != Qualifier::Relation(r)
        {
            self.emit(
                diag(
                    &codes::QUALIFIED_IN_RELATION,
                    span,
                    format!(
                        "`{text}` selects another relation's DOF inside a relation's constraint"
                    ),
                )
                .with_help("constraints between relations belong in GLOBAL_CONSTRAINT"),
            );
        }
    }

    pub(super) fn member(
        &mut self,
        object: &ast::Ident,
        member: &ast::Ident,
        place: Place,
        span: Span,
    ) -> Expr {
        let name = member.text.as_str();
        let known = Dof::parse(name).is_some() || component(name).is_some();
        if !known {
            let mut d = diag(
                &codes::UNKNOWN_SELECTOR,
                member.span,
                format!("unknown selector `{}.{name}`", object.text),
            );
            let members = builtin_names(is_member);
            if let Some(s) = did_you_mean(name, members) {
                d = d
                    .with_help(format!("did you mean `{}.{s}`?", object.text))
                    .with_suggestion(format!("replace with `{s}`"), member.span, s);
            } else {
                d = d.with_help("frame selectors are `ORIGIN`, `X_VECTOR`…`Z_VECTOR`, `X_AXIS`…`Z_AXIS`, `XY_PLANE`, `XZ_PLANE`, `YZ_PLANE` and `TX`…`RZ`");
            }
            self.emit(d);
            return Expr::error(span);
        }
        let Some(q) = self.qualifier(object) else {
            return Expr::error(span);
        };
        if let Some(dof) = Dof::parse(name) {
            self.check_qualified_dof(q, place, span, &format!("{}.{name}", object.text));
            return Expr::new(
                ExprKind::Dof {
                    qualifier: Some(q),
                    dof,
                    at: At::Always,
                },
                real(dof_dim(dof)),
                span,
            );
        }
        let c = component(name).unwrap_or(Component::Origin);
        Expr::new(
            ExprKind::Component {
                qualifier: Some(q),
                component: c,
            },
            component_type(c),
            span,
        )
    }
}

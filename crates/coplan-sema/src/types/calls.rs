//! Typing of calls, by the built-in's kind, argument and result
//! ([`coplan_syntax::builtins`]): DOF selectors with a time, sensors,
//! real-time selectors, measures and real functions.

use coplan_diagnostics::Span;

use super::*;

impl Checker<'_> {
    pub(super) fn dof_arg(&mut self, what: &str, args: &[ast::Expr], span: Span) -> Option<Dof> {
        if args.len() != 1 {
            self.emit(
                diag(
                    &codes::WRONG_ARGUMENT_COUNT,
                    span,
                    format!("`{what}` takes one DOF, found {} arguments", args.len()),
                )
                .with_help(format!("write one DOF: `{what}(TZ)`")),
            );
            return None;
        }
        let a = &args[0];
        if let A::Name(id) = &a.kind {
            if let Some(d) = Dof::parse(&id.text) {
                return Some(d);
            }
            let mut d = diag(
                &codes::UNKNOWN_SELECTOR,
                a.span,
                format!("`{}` is not a DOF", id.text),
            );
            if let Some(s) = did_you_mean(&id.text, builtin_names(is_dof)) {
                d = d.with_help(format!("did you mean `{s}`?")).with_suggestion(
                    format!("replace with `{s}`"),
                    a.span,
                    s,
                );
            } else {
                d = d.with_help("the DOF are `TX`, `TY`, `TZ`, `RX`, `RY`, `RZ`");
            }
            self.emit(d);
            return None;
        }
        if matches!(a.kind, A::Missing) {
            return None;
        }
        self.emit(
            diag(
                &codes::UNKNOWN_SELECTOR,
                a.span,
                format!("`{what}` takes a DOF (`TX` … `RZ`)"),
            )
            .with_help("the DOF are `TX`, `TY`, `TZ`, `RX`, `RY`, `RZ`"),
        );
        None
    }

    /// A call: each kind of callee in a function of its own, the recursion
    /// into the arguments apart from the checks (small stack frames on the
    /// recursive path, see `coplan_syntax::ast::MAX_NESTING`).
    pub(super) fn call(
        &mut self,
        qualifier: Option<&ast::Ident>,
        function_id: &ast::Ident,
        args: &[ast::Expr],
        place: Place,
        span: Span,
    ) -> Expr {
        let fname = function_id.text.as_str();
        // DOF with time argument.
        if let Some(dof) = Dof::parse(fname) {
            return self.dof_call(dof, qualifier, function_id, args, place, span);
        }
        if let Some(qid) = qualifier {
            self.no_qualifier(qid, fname);
        }
        match builtin(fname).map(|b| (b, b.kind)) {
            Some((_, BuiltinKind::Sensor(kind))) => self.sensor_call(kind, function_id, args, span),
            Some((_, BuiltinKind::RealTime(kind))) if kind != RealTimeKind::Duration => {
                self.real_time_call(kind, fname, args, span)
            }
            Some((_, BuiltinKind::Measure(measure))) => {
                if !self.measure_arity(fname, args, span) {
                    return Expr::error(span);
                }
                let a = self.expr(&args[0], place);
                let b = self.expr(&args[1], place);
                self.measure(measure, fname, a, b, span)
            }
            _ => {
                let Some((b, f)) = self.function_arity(function_id, args, span) else {
                    return Expr::error(span);
                };
                let x = self.expr(&args[0], place);
                self.function(b, f, x, span)
            }
        }
    }

    pub(super) fn dof_call(
        &mut self,
        dof: Dof,
        qualifier: Option<&ast::Ident>,
        function_id: &ast::Ident,
        args: &[ast::Expr],
        place: Place,
        span: Span,
    ) -> Expr {
        let fname = function_id.text.as_str();
        let q = match qualifier {
            Some(qid) => match self.qualifier(qid) {
                Some(q) => {
                    self.check_qualified_dof(q, place, span, &format!("{}.{fname}", qid.text));
                    Some(q)
                }
                None => return Expr::error(span),
            },
            None => {
                self.unqualified(place, function_id.span, fname);
                None
            }
        };
        let at = self.time_argument(fname, args, span);
        Expr::new(
            ExprKind::Dof {
                qualifier: q,
                dof,
                at: at.unwrap_or(At::Always),
            },
            real(dof_dim(dof)),
            span,
        )
    }

    pub(super) fn no_qualifier(&mut self, qid: &ast::Ident, fname: &str) {
        self.emit(
            diag(
                &codes::QUALIFIED_IN_RELATION,
                qid.span,
                format!("`{fname}` takes no qualifier"),
            )
            .with_help(format!("write `{fname}(…)`; sensor and real-time selectors refer to the relation they are written in")),
        );
    }

    pub(super) fn sensor_call(
        &mut self,
        kind: SetPointKind,
        function_id: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Expr {
        let fname = function_id.text.as_str();
        let dof = self.dof_arg(fname, args, span);
        let Some(dof) = dof else {
            return Expr::error(span);
        };
        match (kind, dof.is_translation()) {
            (SetPointKind::Torque, true) => {
                let rot = ["RX", "RY", "RZ"][dof.index()];
                self.emit(
                    diag(
                        &codes::TORQUE_ON_TRANSLATION,
                        span,
                        format!(
                            "`TORQUE({})` is not a torque: `{}` is a translation",
                            dof.as_str(),
                            dof.as_str()
                        ),
                    )
                    .with_help(format!(
                        "the torque about that axis is `TORQUE({rot})` (the unit `Nm` stays); a force along it is `FORCE({})` with a unit of force (`N`)",
                        dof.as_str()
                    ))
                    .with_suggestion(format!("replace with `{rot}`"), args[0].span, rot),
                );
                return Expr::error(span);
            }
            (SetPointKind::Force, false) => {
                let tr = ["TX", "TY", "TZ"][dof.index() - 3];
                self.emit(
                    diag(
                        &codes::FORCE_ON_ROTATION,
                        span,
                        format!(
                            "`FORCE({})` is not a force: `{}` is a rotation",
                            dof.as_str(),
                            dof.as_str()
                        ),
                    )
                    .with_help(format!(
                        "the force along that axis is `FORCE({tr})` (the unit `N` stays); a torque about it is `TORQUE({})` with a unit of torque (`Nm`)",
                        dof.as_str()
                    ))
                    .with_suggestion(format!("replace with `{tr}`"), args[0].span, tr),
                );
                return Expr::error(span);
            }
            _ => {}
        }
        let result = builtin(fname).map_or(Quantity::PureNumber, |b| b.result);
        Expr::new(
            ExprKind::Sensor { kind, dof },
            real(quantity_dim(result, Some(dof))),
            span,
        )
    }

    pub(super) fn real_time_call(
        &mut self,
        kind: RealTimeKind,
        fname: &str,
        args: &[ast::Expr],
        span: Span,
    ) -> Expr {
        let Some(dof) = self.dof_arg(fname, args, span) else {
            return Expr::error(span);
        };
        Expr::new(
            ExprKind::RealTime {
                kind,
                dof: Some(dof),
            },
            real(real_time_dim(kind, Some(dof))),
            span,
        )
    }

    /// Whether `DIST`/`ANGLE` has its two arguments (else a diagnostic).
    pub(super) fn measure_arity(&mut self, fname: &str, args: &[ast::Expr], span: Span) -> bool {
        if args.len() != 2 {
            self.emit(
                diag(
                    &codes::WRONG_ARGUMENT_COUNT,
                    span,
                    format!(
                        "`{fname}` takes two frame components, found {} arguments",
                        args.len()
                    ),
                )
                .with_help(format!(
                    "write `{fname}(a, b)` with two frame components (`ORIGIN`, `Z_AXIS`, `XY_PLANE` …)"
                )),
            );
            return false;
        }
        true
    }

    /// `DIST(a, b)` / `ANGLE(a, b)` of typed arguments.
    pub(super) fn measure(
        &mut self,
        measure: Measure,
        fname: &str,
        a: Expr,
        b: Expr,
        span: Span,
    ) -> Expr {
        let mut ok = true;
        for x in [&a, &b] {
            match x.ty {
                Type::Error => ok = false,
                Type::Point | Type::Vector(_) if measure == Measure::Angle => {
                    self.emit(
                        diag(
                            &codes::ANGLE_WITH_POINT,
                            x.span,
                            "`ANGLE` with a point has no meaning",
                        )
                        .with_help("use an axis (`Z_AXIS`) or a plane (`XY_PLANE`); for a point use `DIST`")
                        .with_note("thesis 5.2.2 and appendix B define angles between axes and planes only"),
                    );
                    ok = false;
                }
                Type::Point | Type::Vector(_) | Type::Axis | Type::Plane => {}
                t => {
                    self.type_mismatch(
                        x.span,
                        &format!("`{fname}`"),
                        "a point, an axis or a plane",
                        t,
                    );
                    ok = false;
                }
            }
        }
        if !ok {
            return Expr::error(span);
        }
        if measure == Measure::Dist {
            Expr::new(
                ExprKind::Dist(Box::new(a), Box::new(b)),
                real(quantity_dim(Quantity::Length, None)),
                span,
            )
        } else {
            Expr::new(
                ExprKind::Angle(Box::new(a), Box::new(b)),
                real(Dim::ANGLE),
                span,
            )
        }
    }

    /// The function called, when it is one and has one argument (else a diagnostic).
    pub(super) fn function_arity(
        &mut self,
        function_id: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Option<(&'static Builtin, Function)> {
        let fname = function_id.text.as_str();
        let function = builtin(fname).and_then(|b| match b.kind {
            BuiltinKind::Function(f) => Some((b, f)),
            _ => None,
        });
        let Some(function) = function else {
            let mut d = diag(
                &codes::UNKNOWN_SELECTOR,
                function_id.span,
                format!("unknown function `{fname}`"),
            );
            if let Some(s) = did_you_mean(fname, builtin_names(is_callable)) {
                d = d.with_help(format!("did you mean `{s}`?")).with_suggestion(
                    format!("replace with `{s}`"),
                    function_id.span,
                    s,
                );
            } else {
                d = d.with_help("the functions are EXP, SQRT, SIN, COS, TAN, ACOS, ASIN, ATAN, LOG, DIST and ANGLE");
            }
            self.emit(d);
            return None;
        };
        if args.len() != 1 {
            self.emit(
                diag(
                    &codes::WRONG_ARGUMENT_COUNT,
                    span,
                    format!("`{fname}` takes one argument, found {}", args.len()),
                )
                .with_help(format!("write `{fname}(x)`")),
            );
            return None;
        }
        Some(function)
    }

    /// `f(x)` of a typed argument, by the argument and result of its built-in.
    pub(super) fn function(&mut self, b: &Builtin, f: Function, x: Expr, span: Span) -> Expr {
        let fname = b.name;
        let Type::Real(d) = x.ty else {
            if x.ty != Type::Error {
                self.type_mismatch(x.span, &format!("`{fname}`"), "a real", x.ty);
            }
            return Expr::error(span);
        };
        let accepted = match b.argument {
            Argument::Angle => d.free || d.is_none() || d.same(Dim::ANGLE),
            Argument::PureNumber => d.free || d.is_none(),
            _ => true,
        };
        if !accepted {
            let (wanted, fits) = if b.argument == Argument::Angle {
                ("an angle", what_fits(Dim::ANGLE))
            } else {
                ("a pure number", what_fits(Dim::NONE))
            };
            self.emit(
                diag(
                    &codes::DIMENSION_MISMATCH,
                    x.span,
                    format!("`{fname}` takes {wanted}, found {}", a_dim(d)),
                )
                .with_label(x.span, a_dim(d))
                .with_help(format!("`{fname}` fits {fits}")),
            );
            return Expr::error(span);
        }
        let result = match b.result {
            Quantity::SquareRoot if d.free => Dim::FREE,
            Quantity::SquareRoot => {
                let e = d.exps();
                if e.iter().any(|x| x % 2 != 0) {
                    self.emit(
                        diag(
                            &codes::DIMENSION_MISMATCH,
                            x.span,
                            format!("`{fname}` of {} has no unit", a_dim(d)),
                        )
                        .with_help(format!(
                            "`{fname}` fits a pure number or a square such as an area; divide by a quantity of its unit first (`{fname}(x / 1 mm)`)"
                        )),
                    );
                    return Expr::error(span);
                }
                Dim::from_exps(e.map(|x| x / 2))
            }
            q => quantity_dim(q, None),
        };
        Expr::new(
            ExprKind::Function {
                function: f,
                arg: Box::new(x),
            },
            real(result),
            span,
        )
    }

    pub(super) fn time_argument(
        &mut self,
        fname: &str,
        args: &[ast::Expr],
        span: Span,
    ) -> Option<At> {
        if args.len() != 1 {
            self.emit(
                diag(
                    &codes::WRONG_ARGUMENT_COUNT,
                    span,
                    format!(
                        "`{fname}` takes one time argument (`t`, `0` or `1`), found {}",
                        args.len()
                    ),
                )
                .with_help(format!(
                    "write `{fname}(t)` for all times, `{fname}(0)` for the start, `{fname}(1)` for the end"
                )),
            );
            return None;
        }
        let a = &args[0];
        let at = match &a.kind {
            A::Name(id) if id.text == "t" => Some(At::Always),
            A::Number { value, unit: None } if *value == 0.0 => Some(At::Start),
            A::Number { value, unit: None } if *value == 1.0 => Some(At::End),
            _ => None,
        };
        if at.is_none() {
            self.emit(
                diag(
                    &codes::BAD_TIME_ARGUMENT,
                    a.span,
                    format!("`{fname}` takes the time `t`, `0` or `1`"),
                )
                .with_help(format!("write `{fname}(t)` for all times, `{fname}(0)` for the start, `{fname}(1)` for the end")),
            );
        }
        at
    }
}

//! SymPy node names → arena constructors: the reduction step of the `srepr` parser.
//!
//! Semantics of the less obvious nodes:
//!
//! - `Float('…', precision=N)`: the decimal string rounded to the nearest `f64` (Rust's `parse` is
//!   correctly rounded), for any `N`; a string beyond the `f64` range is an error.
//! - `Integer(n)`: exact when `n` fits in `i64`, otherwise the nearest `f64` (an error beyond the
//!   `f64` range). `Rational(p, q)`: exact when both fit in `i64`, otherwise `p/q` in floating point
//!   (`p` and `q` each rounded, then one division).
//! - `pi`, `E`: the nearest `f64`. `oo`, `-oo` (`Infinity`, `NegativeInfinity`): ±∞ and `nan`: NaN,
//!   as `f64` constants (IEEE semantics from there on). `zoo` (complex infinity) and `I` have no real
//!   value and are errors.
//! - `Heaviside(x)` is `Heaviside(x, 1/2)`, SymPy's default.
//! - `Min`/`Max` with any number of arguments fold pairwise from the left.
//! - `Piecewise(ExprCondPair(e, cond), ...)`: nested selects, first true condition wins. Conditions
//!   are the four order comparisons, `true` and `false`; `false` branches are dropped, branches after
//!   a `true` are unreachable and dropped. Without a `true` branch the value where no condition holds
//!   is NaN (SymPy's `Piecewise` is undefined there).
//! - `Derivative(e, (t, n))`: the `n`-th time derivative (of a state it is the dynamic symbol of
//!   order `n`); not allowed inside model expressions.
//! - Symbol assumptions (`real=True`, ...) are accepted and ignored: symbols are identified by name.

use sinew_sym::{Cmp, Expr, Func, Node, Number};

use super::srepr::{Arg, Fail, FailKind, Guard, Scope, Val};

/// A bare name (`pi`, `oo`, `true`, ...) or a call of one without arguments (`Half()`).
pub(crate) fn bare<'a>(scope: &Scope<'_>, name: &str, off: usize) -> Result<Val<'a>, Fail> {
    let a = scope.arena;
    let e = match name {
        "pi" | "Pi" => a.float(std::f64::consts::PI),
        "E" | "Exp1" => a.float(std::f64::consts::E),
        "oo" | "Infinity" => a.float(f64::INFINITY),
        "NegativeInfinity" => a.float(f64::NEG_INFINITY),
        "nan" | "NaN" => a.float(f64::NAN),
        "Zero" => a.int(0),
        "One" => a.int(1),
        "NegativeOne" => a.int(-1),
        "Half" => a.number(Number::HALF),
        "true" | "True" | "BooleanTrue" => return Ok(Val::Guard(Guard::Always)),
        "false" | "False" | "BooleanFalse" => return Ok(Val::Guard(Guard::Never)),
        _ => return Err(unsupported(name, off)),
    };
    Ok(Val::Expr(e))
}

fn unsupported(name: &str, off: usize) -> Fail {
    Fail {
        offset: off,
        kind: FailKind::Unsupported(name.to_owned()),
    }
}

/// The SymPy class name of a unary function of the core.
fn sympy_name(f: Func) -> &'static str {
    match f {
        Func::Abs => "Abs",
        f => f.name(),
    }
}

/// The unary function of the core called `name` in SymPy.
pub(crate) fn unary(name: &str) -> Option<Func> {
    Func::ALL.into_iter().find(|&f| sympy_name(f) == name)
}

/// Reduces the call `head(args)` that starts at byte `off`.
pub(crate) fn call<'a>(
    scope: &Scope<'_>,
    head: &str,
    off: usize,
    args: &[Arg<'a>],
) -> Result<Val<'a>, Fail> {
    let a = scope.arena;
    let c = Call { head, off, args };
    let e = match head {
        "Symbol" => return symbol(scope, &c),
        "Function" => return Ok(Val::Func(c.name_arg()?)),
        "Integer" => integer(scope, &c)?,
        "Rational" => rational(scope, &c)?,
        "Float" => float(scope, &c)?,
        "Add" => a.sum(c.exprs(0)?),
        "Mul" => a.product(c.exprs(0)?),
        "Pow" => {
            let [b, x] = c.exact::<2>()?;
            a.pow(b, x)
        }
        "sqrt" => a.sqrt(c.exact::<1>()?[0]),
        "log" => match c.exprs(1)?.as_slice() {
            [x] => a.log(*x),
            [x, base] => a.div(a.log(*x), a.log(*base)),
            _ => return Err(c.invalid("expects 1 or 2 arguments")),
        },
        "atan2" => {
            let [y, x] = c.exact::<2>()?;
            a.atan2(y, x)
        }
        "Min" | "Max" => {
            let xs = c.exprs(1)?;
            let fold = |acc, x| {
                if head == "Min" {
                    a.min(acc, x)
                } else {
                    a.max(acc, x)
                }
            };
            xs[1..].iter().copied().fold(xs[0], fold)
        }
        "Heaviside" => match c.exprs(1)?.as_slice() {
            [x] => a.heaviside(*x, a.number(Number::HALF)),
            [x, h0] => a.heaviside(*x, *h0),
            _ => return Err(c.invalid("expects 1 or 2 arguments")),
        },
        "Piecewise" => piecewise(scope, &c)?,
        "ExprCondPair" => {
            c.no_kwargs()?;
            return match args {
                [e, g] => match (&e.val, &g.val) {
                    (Val::Expr(e), Val::Guard(g)) => Ok(Val::Pair(*e, *g)),
                    _ => Err(c.invalid("expects an expression and a condition")),
                },
                _ => Err(c.invalid("expects 2 arguments")),
            };
        }
        "StrictLessThan" | "LessThan" | "StrictGreaterThan" | "GreaterThan" => {
            let cmp = match head {
                "StrictLessThan" => Cmp::Lt,
                "LessThan" => Cmp::Le,
                "StrictGreaterThan" => Cmp::Gt,
                _ => Cmp::Ge,
            };
            let [l, r] = c.exact::<2>()?;
            return Ok(Val::Guard(Guard::Cmp(cmp, l, r)));
        }
        "Tuple" => return tuple(off, args),
        "Derivative" => derivative(scope, &c)?,
        _ => {
            if let Some(f) = unary(head) {
                a.func(f, c.exact::<1>()?[0])
            } else if args.is_empty() {
                return bare(scope, head, off);
            } else {
                return Err(unsupported(head, off));
            }
        }
    };
    Ok(Val::Expr(e))
}

/// A Python tuple `(a, b)` or `Tuple(a, b)`.
pub(crate) fn tuple<'a>(off: usize, args: &[Arg<'a>]) -> Result<Val<'a>, Fail> {
    if let Some(arg) = args.iter().find(|a| a.kw.is_some()) {
        return Err(Fail::syntax(arg.offset, "keyword argument inside a tuple"));
    }
    let _ = off;
    Ok(Val::Tuple(args.iter().map(|a| a.val.clone()).collect()))
}

/// `Function('name')(args)`: a declared function of time applied to the time symbol.
pub(crate) fn apply<'a>(
    scope: &Scope<'_>,
    name: &str,
    off: usize,
    args: &[Arg<'a>],
) -> Result<Val<'a>, Fail> {
    let time_only = matches!(args, [Arg { val: Val::Expr(e), kw: None, .. }] if *e == scope.time);
    if !time_only {
        return Err(Fail::invalid(
            off,
            name,
            format!(
                "an undefined function must be applied to the time symbol `{}` alone",
                scope.time_name
            ),
        ));
    }
    if let Some(d) = scope.declared
        && !d.functions.contains(name)
    {
        return Err(Fail {
            offset: off,
            kind: FailKind::Undeclared(format!("{name}({})", scope.time_name)),
        });
    }
    Ok(Val::Expr(scope.arena.dynamic(name)))
}

/// A call being reduced.
struct Call<'c, 'a> {
    head: &'c str,
    off: usize,
    args: &'c [Arg<'a>],
}

impl<'a> Call<'_, 'a> {
    fn invalid(&self, message: impl Into<String>) -> Fail {
        Fail::invalid(self.off, self.head, message)
    }

    fn no_kwargs(&self) -> Result<(), Fail> {
        match self.args.iter().find_map(|a| a.kw) {
            Some(k) => Err(self.invalid(format!("unexpected keyword argument `{k}`"))),
            None => Ok(()),
        }
    }

    /// Positional arguments (keyword arguments are SymPy assumptions or `precision`: ignored).
    fn positional(&self) -> impl Iterator<Item = &Arg<'a>> {
        self.args.iter().filter(|a| a.kw.is_none())
    }

    /// All arguments as expressions, at least `min` of them, no keywords.
    fn exprs(&self, min: usize) -> Result<Vec<Expr>, Fail> {
        self.no_kwargs()?;
        if self.args.len() < min {
            return Err(self.invalid(format!("expects at least {min} argument(s)")));
        }
        self.args
            .iter()
            .enumerate()
            .map(|(i, a)| match a.val {
                Val::Expr(e) => Ok(e),
                ref other => Err(self.invalid(format!(
                    "argument {} must be an expression, not {}",
                    i + 1,
                    super::srepr::describe(other)
                ))),
            })
            .collect()
    }

    /// Exactly `N` expression arguments.
    fn exact<const N: usize>(&self) -> Result<[Expr; N], Fail> {
        let xs = self.exprs(0)?;
        <[Expr; N]>::try_from(xs)
            .map_err(|xs| self.invalid(format!("expects {N} argument(s), found {}", xs.len())))
    }

    /// The single positional string argument (keywords ignored).
    fn name_arg(&self) -> Result<std::borrow::Cow<'a, str>, Fail> {
        let mut pos = self.positional();
        match (pos.next(), pos.next()) {
            (
                Some(Arg {
                    val: Val::Str(s), ..
                }),
                None,
            ) => Ok(s.clone()),
            _ => Err(self.invalid("expects one string argument (and optional keyword arguments)")),
        }
    }

    /// The single positional integer literal.
    fn int_args(&self) -> Result<Vec<&'a str>, Fail> {
        self.no_kwargs()?;
        self.args
            .iter()
            .map(|a| match a.val {
                Val::Int(s) => Ok(s),
                _ => Err(self.invalid("expects integer literals")),
            })
            .collect()
    }
}

fn symbol<'a>(scope: &Scope<'_>, c: &Call<'_, 'a>) -> Result<Val<'a>, Fail> {
    let name = c.name_arg()?;
    if name == scope.time_name {
        return Ok(Val::Expr(scope.time));
    }
    if let Some(d) = scope.declared
        && !d.parameters.contains(name.as_ref())
    {
        return Err(Fail {
            offset: c.off,
            kind: FailKind::Undeclared(name.into_owned()),
        });
    }
    Ok(Val::Expr(scope.arena.symbol(&name)))
}

/// A decimal integer literal as an exact `i64` or the nearest finite `f64`.
fn int_number(c: &Call<'_, '_>, s: &str) -> Result<Number, Fail> {
    if let Ok(n) = s.parse::<i64>() {
        return Ok(Number::int(n));
    }
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(Number::Float(x)),
        _ => Err(c.invalid(format!("integer {s} is beyond the f64 range"))),
    }
}

fn integer(scope: &Scope<'_>, c: &Call<'_, '_>) -> Result<Expr, Fail> {
    match c.int_args()?.as_slice() {
        [s] => Ok(scope.arena.number(int_number(c, s)?)),
        _ => Err(c.invalid("expects one integer literal")),
    }
}

fn rational(scope: &Scope<'_>, c: &Call<'_, '_>) -> Result<Expr, Fail> {
    let [p, q] = c.int_args()?[..] else {
        return Err(c.invalid("expects two integer literals"));
    };
    let (p, q) = (int_number(c, p)?, int_number(c, q)?);
    if q.is_zero() {
        return Err(c.invalid("zero denominator"));
    }
    let n = match (p, q) {
        (Number::Rational(p, 1), Number::Rational(q, 1)) => {
            Number::rational(p, q).expect("nonzero denominator")
        }
        _ => Number::Float(p.to_f64() / q.to_f64()),
    };
    Ok(scope.arena.number(n))
}

fn float(scope: &Scope<'_>, c: &Call<'_, '_>) -> Result<Expr, Fail> {
    let s = c.name_arg()?;
    let well_formed = s.bytes().any(|b| b.is_ascii_digit())
        && s.bytes()
            .all(|b| b.is_ascii_digit() || b"+-.eE".contains(&b));
    match s.parse::<f64>() {
        Ok(x) if well_formed && x.is_finite() => Ok(scope.arena.float(x)),
        Ok(_) if well_formed => Err(c.invalid(format!("{s} is beyond the f64 range"))),
        _ => Err(c.invalid(format!("`{s}` is not a decimal number"))),
    }
}

fn piecewise(scope: &Scope<'_>, c: &Call<'_, '_>) -> Result<Expr, Fail> {
    let a = scope.arena;
    c.no_kwargs()?;
    let mut branches: Vec<(Expr, Cmp, Expr, Expr)> = Vec::new();
    let mut fallback = a.float(f64::NAN);
    for (i, arg) in c.args.iter().enumerate() {
        let Val::Pair(e, g) = arg.val else {
            return Err(c.invalid(format!("argument {} is not an ExprCondPair", i + 1)));
        };
        match g {
            Guard::Never => {}
            Guard::Always => {
                fallback = e;
                break;
            }
            Guard::Cmp(cmp, l, r) => branches.push((e, cmp, l, r)),
        }
    }
    Ok(branches
        .into_iter()
        .rev()
        .fold(fallback, |acc, (e, cmp, l, r)| a.select(cmp, l, r, e, acc)))
}

fn derivative(scope: &Scope<'_>, c: &Call<'_, '_>) -> Result<Expr, Fail> {
    c.no_kwargs()?;
    let a = scope.arena;
    let Some((
        Arg {
            val: Val::Expr(e), ..
        },
        vars,
    )) = c.args.split_first()
    else {
        return Err(c.invalid("expects an expression and variables"));
    };
    let not_time = || {
        c.invalid(format!(
            "only derivatives in the time `{}` are supported",
            scope.time_name
        ))
    };
    let mut order: u32 = 0;
    for v in vars {
        let k = match &v.val {
            Val::Expr(x) if *x == scope.time => 1,
            Val::Tuple(t) => match t.as_slice() {
                [Val::Expr(x), Val::Int(n)] if *x == scope.time => n
                    .parse::<u32>()
                    .map_err(|_| c.invalid(format!("bad order {n}")))?,
                [Val::Expr(x), Val::Expr(n)] if *x == scope.time => a
                    .as_number(*n)
                    .and_then(|n| n.as_integer())
                    .and_then(|n| u32::try_from(n).ok())
                    .ok_or_else(|| c.invalid("the order must be a nonnegative integer"))?,
                _ => return Err(not_time()),
            },
            _ => return Err(not_time()),
        };
        order = order
            .checked_add(k)
            .ok_or_else(|| c.invalid("order overflows"))?;
    }
    if vars.is_empty() {
        return Err(c.invalid("expects at least one variable"));
    }
    let d = match a.node(*e) {
        Node::Dynamic(name, k) => {
            let total = k
                .checked_add(order)
                .ok_or_else(|| c.invalid("order overflows"))?;
            a.dynamic_derivative(&a.name_str(name), total)
        }
        // In a model expression the derivative is an error anyway: name it without computing it
        // (differentiating a compound expression `order` times can take unbounded time).
        _ if scope.declared.is_some() => {
            let text = format!(
                "Derivative({}, ({}, {order}))",
                a.display(*e),
                scope.time_name
            );
            return Err(Fail {
                offset: c.off,
                kind: FailKind::Derivative(text),
            });
        }
        _ => compound_derivative(scope, c, *e, order)?,
    };
    if scope.declared.is_some() {
        return Err(Fail {
            offset: c.off,
            kind: FailKind::Derivative(a.display(d).to_string()),
        });
    }
    Ok(d)
}

/// Highest order of a time derivative of a compound expression (`Derivative(sin(q(t)), (t, n))`);
/// a state's own derivative `q^(n)(t)` has no limit. Each order multiplies the size of a product
/// by up to its number of factors, so the order and the expression are both bounded.
pub const MAX_DERIVATIVE_ORDER: u32 = 4;

/// Largest expression (in DAG nodes) whose time derivative [`derivative`] computes.
pub const MAX_DERIVATIVE_NODES: usize = 2_000;

/// The `order`-th time derivative of the compound expression `e`, within the limits above.
fn compound_derivative(
    scope: &Scope<'_>,
    c: &Call<'_, '_>,
    e: Expr,
    order: u32,
) -> Result<Expr, Fail> {
    let a = scope.arena;
    if order > MAX_DERIVATIVE_ORDER {
        return Err(c.invalid(format!(
            "order {order} of a derivative of a compound expression is above the limit {MAX_DERIVATIVE_ORDER}"
        )));
    }
    let mut d = e;
    for _ in 0..order {
        let nodes = a.reachable(&[d]).len();
        if nodes > MAX_DERIVATIVE_NODES {
            return Err(c.invalid(format!(
                "the expression to differentiate has {nodes} nodes, above the limit {MAX_DERIVATIVE_NODES}"
            )));
        }
        d = a.dt(d);
    }
    Ok(d)
}

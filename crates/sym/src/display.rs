//! Printing in a readable, SymPy-like syntax: `2*x + sin(q1(t))/lA`.

use std::fmt;

use crate::arena::Arena;
use crate::node::{Expr, Node};
use crate::number::Number;

/// A printable view of an expression (see [`Arena::display`]).
pub struct Display<'a> {
    arena: &'a Arena,
    expr: Expr,
}

impl Arena {
    /// A value that prints `e`. The whole tree is printed (shared parts repeatedly), so this is for
    /// humans and small expressions; use [`Arena::metrics`] to size large ones first.
    pub fn display(&self, e: Expr) -> Display<'_> {
        Display {
            arena: self,
            expr: e,
        }
    }
}

const ADD: u8 = 1;
const MUL: u8 = 2;
const POW: u8 = 3;

impl fmt::Display for Display<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_expr(self.arena, self.expr, 0, f)
    }
}

fn write_number(n: Number, prec: u8, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    let needs = match n {
        Number::Rational(_, d) if d != 1 => prec >= MUL,
        _ => n.is_negative() && prec >= ADD,
    };
    if needs {
        write!(f, "({n})")
    } else {
        write!(f, "{n}")
    }
}

fn write_expr(a: &Arena, e: Expr, prec: u8, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    match a.node(e) {
        Node::Num(n) => write_number(n, prec, f),
        Node::Symbol(n) => write!(f, "{}", a.name_str(n)),
        Node::Time => write!(f, "t"),
        Node::Dynamic(n, 0) => write!(f, "{}(t)", a.name_str(n)),
        Node::Dynamic(n, 1) => write!(f, "Derivative({}(t), t)", a.name_str(n)),
        Node::Dynamic(n, k) => write!(f, "Derivative({}(t), (t, {k}))", a.name_str(n)),
        Node::Add(xs) => {
            if prec > ADD {
                write!(f, "(")?;
            }
            for (i, &x) in xs.iter().enumerate() {
                let (c, rest) = a.split_coefficient(x);
                if i > 0 && c.is_negative() {
                    write!(f, " - ")?;
                    write_term(a, -c, rest, f)?;
                } else {
                    if i > 0 {
                        write!(f, " + ")?;
                    }
                    write_expr(a, x, ADD, f)?;
                }
            }
            if prec > ADD {
                write!(f, ")")?;
            }
            Ok(())
        }
        Node::Mul(_) => {
            let (c, rest) = a.split_coefficient(e);
            if prec > MUL {
                write!(f, "(")?;
            }
            write_term(a, c, rest, f)?;
            if prec > MUL {
                write!(f, ")")?;
            }
            Ok(())
        }
        Node::Pow(b, x) => {
            match a.as_number(x) {
                Some(Number::Rational(1, 2)) => {
                    write!(f, "sqrt(")?;
                    write_expr(a, b, 0, f)?;
                    return write!(f, ")");
                }
                Some(n) if n.is_negative() => {
                    // b^-k prints as 1/b^k
                    write!(f, "1/")?;
                    return write_power(a, b, a.number(-n), f);
                }
                _ => {}
            }
            if prec > POW {
                write!(f, "(")?;
            }
            write_power(a, b, x, f)?;
            if prec > POW {
                write!(f, ")")?;
            }
            Ok(())
        }
        Node::Func(func, x) => {
            write!(f, "{}(", func.name())?;
            write_expr(a, x, 0, f)?;
            write!(f, ")")
        }
        Node::Func2(func, x, y) => {
            write!(f, "{}(", func.name())?;
            write_expr(a, x, 0, f)?;
            write!(f, ", ")?;
            write_expr(a, y, 0, f)?;
            write!(f, ")")
        }
        Node::Select {
            cmp,
            lhs,
            rhs,
            then,
            otherwise,
        } => {
            write!(f, "Piecewise((")?;
            write_expr(a, then, 0, f)?;
            write!(f, ", ")?;
            write_expr(a, lhs, ADD, f)?;
            write!(f, " {} ", cmp.symbol())?;
            write_expr(a, rhs, ADD, f)?;
            write!(f, "), (")?;
            write_expr(a, otherwise, 0, f)?;
            write!(f, ", True))")
        }
    }
}

fn write_power(a: &Arena, b: Expr, x: Expr, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    if a.as_number(x).is_some_and(|n| n.is_one()) {
        return write_expr(a, b, POW + 1, f);
    }
    write_expr(a, b, POW + 1, f)?;
    write!(f, "**")?;
    write_expr(a, x, POW + 1, f)
}

/// Writes `c * rest` with factors of negative numeric exponent moved to a denominator.
fn write_term(a: &Arena, c: Number, rest: Expr, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    let factors: Vec<Expr> = match a.node(rest) {
        Node::Mul(xs) => xs.to_vec(),
        _ => vec![rest],
    };
    let mut num = Vec::new();
    let mut den = Vec::new();
    for x in factors {
        match a.node(x) {
            Node::Pow(b, k) if a.as_number(k).is_some_and(|n| n.is_negative()) => {
                let n = a.as_number(k).expect("checked");
                den.push((b, -n));
            }
            Node::Num(n) if n.is_one() => {}
            _ => num.push(x),
        }
    }
    let mut first = true;
    if c == Number::MINUS_ONE && !num.is_empty() {
        write!(f, "-")?;
    } else if !c.is_one() || num.is_empty() {
        write_number(c, MUL, f)?;
        first = false;
    }
    for x in num {
        if !first {
            write!(f, "*")?;
        }
        write_expr(a, x, MUL, f)?;
        first = false;
    }
    if !den.is_empty() {
        write!(f, "/")?;
        let paren = den.len() > 1;
        if paren {
            write!(f, "(")?;
        }
        for (i, (b, k)) in den.into_iter().enumerate() {
            if i > 0 {
                write!(f, "*")?;
            }
            let kk = a.number(k);
            write_power(a, b, kk, f)?;
        }
        if paren {
            write!(f, ")")?;
        }
    }
    Ok(())
}

//! The `sympy.srepr` reader: a hand-written lexer and an iterative shift-reduce parser.
//!
//! `srepr` text is a tree of calls: `Head(arg, ..., key=value)`, plus string and integer literals,
//! bare names (`pi`, `oo`, `true`), Python tuples `(a, b)`, the application `Function('q1')(t)` and
//! a unary minus (`-oo`). The parser keeps an explicit stack of open calls, so no input can
//! overflow the native stack; nesting deeper than [`MAX_DEPTH`] is rejected with
//! [`ImportError::TooDeep`]. Each call is reduced to an arena expression as soon as its `)` is
//! read (see [`nodes`](super::nodes)), so shared subexpressions are hash-consed while parsing and no
//! syntax tree is kept.

use std::borrow::Cow;
use std::cell::RefCell;

use sinew_sym::{Arena, Cmp, Expr, FxHashMap, FxHashSet};

use super::error::ImportError;
use super::nodes;

/// The deepest nesting of calls and tuples accepted in one expression.
///
/// SymPy's flattened `Add`/`Mul` keep real models shallow (the arm-lever tutorial nests 26 levels);
/// the limit guards the reader and every recursive consumer downstream against adversarial input.
pub const MAX_DEPTH: usize = 1000;

/// The names an expression may use: the time symbol and, for model expressions, the declared
/// parameters and functions of time (states and inputs).
pub(crate) struct Scope<'s> {
    /// The arena to build in.
    pub arena: &'s Arena,
    /// Name of the time symbol (`t`).
    pub time_name: &'s str,
    /// The time atom of `arena`.
    pub time: Expr,
    /// `None` while reading declarations (any name allowed, derivatives allowed).
    pub declared: Option<&'s Declared>,
    /// Leaf calls already reduced in this scope (`Symbol('lA', real=True)`, `Float('0.5',
    /// precision=53)`, `Function('q1')(Symbol('t'))`), by their exact text: a model repeats a few
    /// hundred distinct leaves tens of thousands of times, so a repeat skips lexing and reducing.
    leaves: RefCell<FxHashMap<Box<str>, Expr>>,
    /// Reductions already done in this scope, by head and argument ids (`[head, args...]`): a
    /// repeated subtree reduces its children to the same ids, so its own reduction (the costly
    /// canonical sum or product) is looked up instead of redone.
    reductions: RefCell<FxHashMap<Box<[u32]>, Expr>>,
}

impl<'s> Scope<'s> {
    /// A scope building in `arena` with the time symbol called `time_name`.
    pub(crate) fn new(
        arena: &'s Arena,
        time_name: &'s str,
        declared: Option<&'s Declared>,
    ) -> Scope<'s> {
        Scope {
            arena,
            time_name,
            time: arena.time(),
            declared,
            leaves: RefCell::default(),
            reductions: RefCell::default(),
        }
    }
}

/// A small id for the heads whose reductions are memoised: the arithmetic nodes and the unary
/// functions, whose arguments are all expressions.
fn memo_head(name: &str) -> Option<u32> {
    match name {
        "Add" => Some(1),
        "Mul" => Some(2),
        "Pow" => Some(3),
        _ => nodes::unary(name).map(|f| 16 + f as u32),
    }
}

/// Heads whose calls are leaves (no nested calls, except the time symbol in an application).
fn is_leaf_head(name: &str) -> bool {
    matches!(
        name,
        "Symbol" | "Integer" | "Float" | "Rational" | "Function"
    )
}

/// End (exclusive) of the leaf call whose `(` is at `open`, by a string-aware scan: the matching
/// `)` of a call without nested parentheses, and for `Function('f')` the following application
/// `(…)` with at most one level of nesting. `None` if the text does not have that shape.
fn leaf_end(text: &str, open: usize, function: bool) -> Option<usize> {
    let b = text.as_bytes();
    let scan = |mut i: usize, max_depth: usize| -> Option<usize> {
        let mut depth = 0usize;
        let mut quote: Option<u8> = None;
        while let Some(&c) = b.get(i) {
            match (quote, c) {
                (Some(_), b'\\') => i += 1,
                (Some(q), c) if c == q => quote = None,
                (Some(_), _) => {}
                (None, b'\'' | b'"') => quote = Some(c),
                (None, b'(') => {
                    depth += 1;
                    if depth > max_depth {
                        return None;
                    }
                }
                (None, b')') if depth == 0 => return Some(i + 1),
                (None, b')') => depth -= 1,
                _ => {}
            }
            i += 1;
        }
        None
    };
    let end = scan(open + 1, 0)?;
    if !function {
        return Some(end);
    }
    if b.get(end) != Some(&b'(') {
        return None;
    }
    scan(end + 1, 1)
}

/// Declared names of a model.
#[derive(Default)]
pub(crate) struct Declared {
    /// Parameter symbols.
    pub parameters: FxHashSet<String>,
    /// States and inputs (functions of time).
    pub functions: FxHashSet<String>,
}

/// A failure inside one expression string, before the field is known; offsets are byte offsets.
#[derive(Debug)]
pub(crate) struct Fail {
    /// Byte offset of the offending token.
    pub offset: usize,
    /// What went wrong.
    pub kind: FailKind,
}

/// The kinds of [`Fail`], one per expression variant of [`ImportError`].
#[derive(Debug)]
pub(crate) enum FailKind {
    Syntax(String),
    Unsupported(String),
    Invalid { node: String, message: String },
    TooDeep,
    Undeclared(String),
    Derivative(String),
}

impl Fail {
    pub(crate) fn syntax(offset: usize, message: impl Into<String>) -> Fail {
        Fail {
            offset,
            kind: FailKind::Syntax(message.into()),
        }
    }

    pub(crate) fn invalid(offset: usize, node: &str, message: impl Into<String>) -> Fail {
        Fail {
            offset,
            kind: FailKind::Invalid {
                node: node.to_owned(),
                message: message.into(),
            },
        }
    }

    /// The public error, with the field name and the offset converted to characters.
    pub(crate) fn into_error(self, field: &str, text: &str) -> ImportError {
        let field = field.to_owned();
        let offset = text
            .get(..self.offset)
            .map_or(self.offset, |s| s.chars().count());
        match self.kind {
            FailKind::Syntax(message) => ImportError::Syntax {
                field,
                offset,
                message,
            },
            FailKind::Unsupported(node) => ImportError::UnsupportedNode {
                field,
                node,
                offset,
            },
            FailKind::Invalid { node, message } => ImportError::InvalidNode {
                field,
                node,
                offset,
                message,
            },
            FailKind::TooDeep => ImportError::TooDeep {
                field,
                offset,
                limit: MAX_DEPTH,
            },
            FailKind::Undeclared(name) => ImportError::UndeclaredSymbol {
                field,
                name,
                offset,
            },
            FailKind::Derivative(expr) => ImportError::Derivative {
                field,
                expr,
                offset,
            },
        }
    }
}

/// A condition of a `Piecewise` branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Guard {
    /// `true`.
    Always,
    /// `false`.
    Never,
    /// `lhs <cmp> rhs`.
    Cmp(Cmp, Expr, Expr),
}

/// A reduced value: what a call, literal or name stands for.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Val<'a> {
    /// An expression.
    Expr(Expr),
    /// A boolean or a comparison.
    Guard(Guard),
    /// `ExprCondPair(e, cond)`.
    Pair(Expr, Guard),
    /// A string literal.
    Str(Cow<'a, str>),
    /// An integer literal, as written (optional `-`, digits).
    Int(&'a str),
    /// A tuple `(a, b)` or `Tuple(a, b)`.
    Tuple(Vec<Val<'a>>),
    /// `Function('name')`, waiting to be applied.
    Func(Cow<'a, str>),
}

/// One argument of a call.
#[derive(Debug, Clone)]
pub(crate) struct Arg<'a> {
    /// The value.
    pub val: Val<'a>,
    /// Byte offset where it starts.
    pub offset: usize,
    /// `Some(key)` for a keyword argument `key=value`.
    pub kw: Option<&'a str>,
}

#[derive(Debug, Clone, PartialEq)]
enum Tok<'a> {
    Ident(&'a str),
    Str(Cow<'a, str>),
    Int(&'a str),
    LParen,
    RParen,
    Comma,
    Equals,
    Minus,
    End,
}

struct Lexer<'a> {
    text: &'a str,
    pos: usize,
}

impl<'a> Lexer<'a> {
    /// The next token and its byte offset.
    fn next(&mut self) -> Result<(Tok<'a>, usize), Fail> {
        let bytes = self.text.as_bytes();
        while self.pos < bytes.len() && bytes[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        let start = self.pos;
        let Some(&c) = bytes.get(start) else {
            return Ok((Tok::End, start));
        };
        let single = |t| Ok((t, start));
        match c {
            b'(' => {
                self.pos += 1;
                single(Tok::LParen)
            }
            b')' => {
                self.pos += 1;
                single(Tok::RParen)
            }
            b',' => {
                self.pos += 1;
                single(Tok::Comma)
            }
            b'=' => {
                self.pos += 1;
                single(Tok::Equals)
            }
            b'-' if bytes.get(start + 1).is_some_and(u8::is_ascii_digit) => {
                self.pos += 1;
                Ok((Tok::Int(self.digits(start)), start))
            }
            b'-' => {
                self.pos += 1;
                single(Tok::Minus)
            }
            b'0'..=b'9' => Ok((Tok::Int(self.digits(start)), start)),
            b'\'' | b'"' => self.string(c).map(|s| (Tok::Str(s), start)),
            c if c.is_ascii_alphabetic() || c == b'_' => {
                while bytes
                    .get(self.pos)
                    .is_some_and(|b| b.is_ascii_alphanumeric() || *b == b'_')
                {
                    self.pos += 1;
                }
                Ok((Tok::Ident(&self.text[start..self.pos]), start))
            }
            _ => {
                let ch = self.text[start..].chars().next().unwrap_or('?');
                Err(Fail::syntax(start, format!("unexpected character `{ch}`")))
            }
        }
    }

    /// Digits from `self.pos` on; returns the literal from `start` (which may include a `-`).
    fn digits(&mut self, start: usize) -> &'a str {
        let bytes = self.text.as_bytes();
        while bytes.get(self.pos).is_some_and(u8::is_ascii_digit) {
            self.pos += 1;
        }
        &self.text[start..self.pos]
    }

    /// A Python string literal in `quote`s, with the escapes `repr` writes. The quotes and the
    /// backslash are ASCII, so a byte scan finds them (UTF-8 continuation bytes never are).
    fn string(&mut self, quote: u8) -> Result<Cow<'a, str>, Fail> {
        let start = self.pos;
        let bytes = self.text.as_bytes();
        let mut i = start + 1;
        let mut chunk = i; // start of the text not yet copied into `owned`
        let mut owned: Option<String> = None;
        loop {
            let Some(&b) = bytes.get(i) else {
                return Err(Fail::syntax(start, "unterminated string literal"));
            };
            if b == quote {
                self.pos = i + 1;
                return Ok(match owned {
                    Some(mut s) => {
                        s.push_str(&self.text[chunk..i]);
                        Cow::Owned(s)
                    }
                    None => Cow::Borrowed(&self.text[chunk..i]),
                });
            }
            if b == b'\\' {
                let esc = match bytes.get(i + 1) {
                    Some(b'\\') => '\\',
                    Some(b'\'') => '\'',
                    Some(b'"') => '"',
                    Some(b'n') => '\n',
                    Some(b't') => '\t',
                    _ => return Err(Fail::syntax(i, "unsupported escape in string literal")),
                };
                let s = owned.get_or_insert_with(String::new);
                s.push_str(&self.text[chunk..i]);
                s.push(esc);
                i += 2;
                chunk = i;
                continue;
            }
            i += 1;
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Expect {
    /// A value must come next (after `-` or `key=`).
    Value,
    /// A value or the closing `)` (after `(` or `,`).
    ValueOrClose,
    /// `,` or `)` (after a value); at the top level, the end.
    SepOrClose,
}

enum Head<'a> {
    Root,
    Call(&'a str),
    Tuple,
    Apply(Cow<'a, str>),
}

struct Frame<'a> {
    head: Head<'a>,
    /// Byte offset of the head's name (of `(` for a tuple).
    offset: usize,
    /// Index of this frame's first argument in the value stack.
    base: usize,
    expect: Expect,
    pending_kw: Option<&'a str>,
    /// Byte offset of a `-` waiting for its operand.
    pending_neg: Option<usize>,
}

impl<'a> Frame<'a> {
    fn new(head: Head<'a>, offset: usize, base: usize, expect: Expect) -> Frame<'a> {
        Frame {
            head,
            offset,
            base,
            expect,
            pending_kw: None,
            pending_neg: None,
        }
    }
}

struct Parser<'a, 's> {
    lexer: Lexer<'a>,
    peeked: Option<(Tok<'a>, usize)>,
    scope: &'s Scope<'s>,
    frames: Vec<Frame<'a>>,
    vals: Vec<Arg<'a>>,
}

/// Parses one `srepr` string into a reduced value.
pub(crate) fn parse_val<'a>(text: &'a str, scope: &Scope<'_>) -> Result<Val<'a>, Fail> {
    let mut p = Parser {
        lexer: Lexer { text, pos: 0 },
        peeked: None,
        scope,
        frames: vec![Frame::new(Head::Root, 0, 0, Expect::Value)],
        vals: Vec::new(),
    };
    p.run()
}

/// Parses one `srepr` string that must denote an expression.
pub(crate) fn parse_expr_in(text: &str, scope: &Scope<'_>) -> Result<Expr, Fail> {
    match parse_val(text, scope)? {
        Val::Expr(e) => Ok(e),
        other => Err(Fail::syntax(
            0,
            format!("not an expression but {}", describe(&other)),
        )),
    }
}

/// A short description of a value's kind, for messages.
pub(crate) fn describe(v: &Val<'_>) -> &'static str {
    match v {
        Val::Expr(_) => "an expression",
        Val::Guard(_) => "a condition",
        Val::Pair(..) => "an ExprCondPair",
        Val::Str(_) => "a string",
        Val::Int(_) => "an integer literal",
        Val::Tuple(_) => "a tuple",
        Val::Func(_) => "an unapplied Function",
    }
}

impl<'a> Parser<'a, '_> {
    fn next(&mut self) -> Result<(Tok<'a>, usize), Fail> {
        match self.peeked.take() {
            Some(t) => Ok(t),
            None => self.lexer.next(),
        }
    }

    fn peek(&mut self) -> Result<&Tok<'a>, Fail> {
        if self.peeked.is_none() {
            self.peeked = Some(self.lexer.next()?);
        }
        Ok(&self.peeked.as_ref().expect("just filled").0)
    }

    fn top(&mut self) -> &mut Frame<'a> {
        self.frames
            .last_mut()
            .expect("the root frame is never popped")
    }

    fn run(&mut self) -> Result<Val<'a>, Fail> {
        loop {
            let (tok, off) = self.next()?;
            match tok {
                Tok::Ident(name) => match self.peek()? {
                    Tok::LParen => {
                        let (_, paren) = self.next()?;
                        self.expect_value(off)?;
                        if is_leaf_head(name) && self.cached_leaf(name, off, paren)? {
                            continue;
                        }
                        self.open(Head::Call(name), off, paren)?;
                    }
                    Tok::Equals => {
                        self.next()?;
                        let frame = self.top();
                        if matches!(frame.head, Head::Root) || frame.expect != Expect::ValueOrClose
                        {
                            return Err(Fail::syntax(off, "unexpected keyword argument"));
                        }
                        frame.pending_kw = Some(name);
                        frame.expect = Expect::Value;
                    }
                    _ => {
                        let v = nodes::bare(self.scope, name, off)?;
                        self.deliver(v, off)?;
                    }
                },
                Tok::Str(s) => self.deliver(Val::Str(s), off)?,
                Tok::Int(s) => self.deliver(Val::Int(s), off)?,
                Tok::Minus => {
                    self.expect_value(off)?;
                    let frame = self.top();
                    frame.pending_neg = Some(off);
                    frame.expect = Expect::Value;
                }
                Tok::LParen => self.lparen(off)?,
                Tok::Comma => {
                    // `(,` and `,,` have no value before the comma (they used to be accepted as if absent).
                    if self.top().expect == Expect::ValueOrClose {
                        return Err(Fail::syntax(off, "expected a value before `,`"));
                    }
                    self.close_value(off, "`,`")?;
                    if matches!(self.top().head, Head::Root) {
                        return Err(Fail::syntax(off, "unexpected `,` at the top level"));
                    }
                    self.top().expect = Expect::ValueOrClose;
                }
                Tok::RParen => self.rparen(off)?,
                Tok::Equals => return Err(Fail::syntax(off, "unexpected `=`")),
                Tok::End => return self.finish(off),
            }
        }
    }

    /// Checks that a value may start here.
    fn expect_value(&mut self, off: usize) -> Result<(), Fail> {
        let root = self.frames.len() == 1;
        match self.top().expect {
            Expect::SepOrClose if root => {
                Err(Fail::syntax(off, "expected the end of the expression"))
            }
            Expect::SepOrClose => Err(Fail::syntax(off, "expected `,` or `)`")),
            _ => Ok(()),
        }
    }

    /// Checks that the current value is complete before `what` (a `,` or `)`).
    fn close_value(&mut self, off: usize, what: &str) -> Result<(), Fail> {
        let frame = self.top();
        if frame.expect == Expect::Value {
            return Err(Fail::syntax(off, format!("expected a value before {what}")));
        }
        if frame.expect == Expect::SepOrClose
            && (frame.pending_kw.is_some() || frame.pending_neg.is_some())
        {
            // Only an unapplied `Function('f')` leaves these pending.
            return Err(Fail::syntax(
                off,
                "a `Function` must be applied to the time symbol",
            ));
        }
        Ok(())
    }

    fn open(&mut self, head: Head<'a>, offset: usize, paren: usize) -> Result<(), Fail> {
        if self.frames.len() > MAX_DEPTH {
            return Err(Fail {
                offset: paren,
                kind: FailKind::TooDeep,
            });
        }
        let base = self.vals.len();
        self.frames
            .push(Frame::new(head, offset, base, Expect::ValueOrClose));
        Ok(())
    }

    /// `(` not preceded by a name: a tuple, or the application of a `Function('f')`.
    fn lparen(&mut self, off: usize) -> Result<(), Fail> {
        let frame = self.frames.last().expect("root");
        let last_is_func = frame.expect == Expect::SepOrClose
            && self.vals.len() > frame.base
            && matches!(self.vals.last().map(|a| &a.val), Some(Val::Func(_)));
        if last_is_func {
            let arg = self.vals.pop().expect("checked");
            let Val::Func(name) = arg.val else {
                unreachable!()
            };
            self.top().expect = Expect::ValueOrClose; // the application replaces the Function value
            self.open(Head::Apply(name), arg.offset, off)
        } else {
            self.expect_value(off)?;
            self.open(Head::Tuple, off, off)
        }
    }

    /// Delivers the leaf call `name(` at `off` from the cache if its text was reduced before.
    fn cached_leaf(&mut self, name: &str, off: usize, paren: usize) -> Result<bool, Fail> {
        let text = self.lexer.text;
        let Some(end) = leaf_end(text, paren, name == "Function") else {
            return Ok(false);
        };
        let hit = self.scope.leaves.borrow().get(&text[off..end]).copied();
        match hit {
            Some(e) => {
                self.lexer.pos = end;
                self.deliver(Val::Expr(e), off)?;
                Ok(true)
            }
            None => Ok(false),
        }
    }

    /// Remembers a reduced leaf call spanning `start..=close`.
    fn remember_leaf(&self, start: usize, close: usize, val: &Val<'_>) {
        if let Val::Expr(e) = val {
            let key: Box<str> = self.lexer.text[start..=close].into();
            self.scope.leaves.borrow_mut().insert(key, *e);
        }
    }

    /// Reduces a call of a memoised head whose arguments start at `base`.
    fn reduce_memoised(
        &mut self,
        id: u32,
        name: &str,
        off: usize,
        base: usize,
    ) -> Result<Val<'a>, Fail> {
        let args = &self.vals[base..];
        let mut key = Vec::with_capacity(args.len() + 1);
        key.push(id);
        for a in args {
            match (&a.val, a.kw) {
                (Val::Expr(e), None) => key.push(e.index() as u32),
                // Not plain expressions: let the reduction report the error.
                _ => return nodes::call(self.scope, name, off, args),
            }
        }
        if let Some(&e) = self.scope.reductions.borrow().get(key.as_slice()) {
            return Ok(Val::Expr(e));
        }
        let val = nodes::call(self.scope, name, off, args)?;
        if let Val::Expr(e) = val {
            self.scope
                .reductions
                .borrow_mut()
                .insert(key.into_boxed_slice(), e);
        }
        Ok(val)
    }

    fn rparen(&mut self, off: usize) -> Result<(), Fail> {
        if self.frames.len() == 1 {
            return Err(Fail::syntax(off, "unbalanced `)`"));
        }
        self.close_value(off, "`)`")?;
        let frame = self.frames.pop().expect("checked");
        let args = &self.vals[frame.base..];
        let (val, leaf) = match frame.head {
            Head::Root => unreachable!("the root is never popped here"),
            Head::Call(name) => match memo_head(name) {
                Some(id) => (
                    self.reduce_memoised(id, name, frame.offset, frame.base)?,
                    false,
                ),
                None => (
                    nodes::call(self.scope, name, frame.offset, args)?,
                    is_leaf_head(name) && name != "Function",
                ),
            },
            Head::Tuple => (nodes::tuple(frame.offset, args)?, false),
            Head::Apply(name) => (nodes::apply(self.scope, &name, frame.offset, args)?, true),
        };
        if leaf {
            self.remember_leaf(frame.offset, off, &val);
        }
        self.vals.truncate(frame.base);
        self.deliver(val, frame.offset)
    }

    /// Hands a completed value to the innermost open frame.
    fn deliver(&mut self, val: Val<'a>, offset: usize) -> Result<(), Fail> {
        self.expect_value(offset)?;
        if matches!(val, Val::Func(_)) {
            // Keep `-` and `key=` pending until the application `(t)` has been read.
            self.vals.push(Arg {
                val,
                offset,
                kw: None,
            });
            self.top().expect = Expect::SepOrClose;
            return Ok(());
        }
        let (neg, kw) = {
            let frame = self.top();
            (frame.pending_neg.take(), frame.pending_kw.take())
        };
        let val = match (neg, val) {
            (None, v) => v,
            (Some(_), Val::Expr(e)) => Val::Expr(self.scope.arena.neg(e)),
            (Some(minus), other) => {
                return Err(Fail::syntax(
                    minus,
                    format!("`-` must precede an expression, not {}", describe(&other)),
                ));
            }
        };
        self.vals.push(Arg { val, offset, kw });
        self.top().expect = Expect::SepOrClose;
        Ok(())
    }

    fn finish(&mut self, off: usize) -> Result<Val<'a>, Fail> {
        if self.frames.len() > 1 {
            return Err(Fail::syntax(
                off,
                "unexpected end of the expression: missing `)`",
            ));
        }
        self.close_value(off, "the end")?;
        match self.vals.pop() {
            Some(arg) if self.top().expect == Expect::SepOrClose => Ok(arg.val),
            _ => Err(Fail::syntax(off, "empty expression")),
        }
    }
}

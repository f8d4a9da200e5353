//! Expressions of the model file: parameter arithmetic and linear motions.
//!
//! Grammar (hand-written because it is part of our own file format):
//!
//! ```text
//! expr    := term (("+" | "-") term)*
//! term    := unary (("*" | "/") unary)*
//! unary   := ("-" | "+") unary | power
//! power   := primary ("^" unary)?          right-associative; -x^2 = -(x^2)
//! primary := number | name | "(" expr ")"
//! ```
//!
//! Names start with a letter or `_` and may hold letters, digits, `_` and `.`.

mod linear;
mod parse;

pub use linear::{LinearForm, SparseForm, Symbol};
pub use parse::parse;

use std::ops::Range;

/// An expression from a model file with what is needed to locate it.
#[derive(Debug, Clone)]
pub struct Field {
    /// The expression text as written.
    pub text: String,
    /// The parsed expression.
    pub expr: Expr,
    /// Label of the entry, e.g. ``elements[2] `knee`.stretch``.
    pub entry: String,
    /// Byte offset in the file of the expression's first character.
    pub(crate) base: usize,
}

/// A parsed expression; every node keeps the byte range of its source text.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    /// What the node is.
    pub kind: ExprKind,
    /// Byte range of this node within the expression text.
    pub span: Range<usize>,
}

/// The kinds of expression node.
#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// A numeric literal.
    Number(f64),
    /// A parameter, coordinate or input symbol.
    Name(String),
    /// Unary minus.
    Neg(Box<Expr>),
    /// A binary operation.
    Binary(BinOp, Box<Expr>, Box<Expr>),
}

/// Binary operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`
    Pow,
}

/// Why an expression could not be parsed or evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ExprError {
    /// The text is not a well-formed expression.
    #[error("syntax error at character {}: {message}", .offset + 1)]
    Syntax {
        /// Byte offset within the expression.
        offset: usize,
        /// What was expected.
        message: String,
    },
    /// A name that is not a parameter, coordinate or input symbol.
    #[error("unknown name `{name}`")]
    UnknownName {
        /// The name as written.
        name: String,
        /// Byte offset within the expression.
        offset: usize,
    },
    /// A product, quotient or power of motions.
    #[error("`{term}` is not linear in the coordinates and inputs")]
    NonLinear {
        /// The offending sub-expression as written.
        term: String,
        /// Byte offset within the expression.
        offset: usize,
    },
    /// A motion-free expression where coordinates appear (e.g. a parameter).
    #[error("`{name}` is a coordinate or input and cannot appear here")]
    MotionNotAllowed {
        /// The name as written.
        name: String,
        /// Byte offset within the expression.
        offset: usize,
    },
    /// Division by zero.
    #[error("division by zero in `{term}`")]
    DivisionByZero {
        /// The offending sub-expression as written.
        term: String,
        /// Byte offset within the expression.
        offset: usize,
    },
    /// The result of an operation is infinite or not a number.
    #[error("`{term}` is not a finite number")]
    NotFinite {
        /// The offending sub-expression as written.
        term: String,
        /// Byte offset within the expression.
        offset: usize,
    },
}

impl ExprError {
    /// Byte offset of the problem within the expression text.
    pub fn offset(&self) -> usize {
        match self {
            ExprError::Syntax { offset, .. }
            | ExprError::UnknownName { offset, .. }
            | ExprError::NonLinear { offset, .. }
            | ExprError::MotionNotAllowed { offset, .. }
            | ExprError::DivisionByZero { offset, .. }
            | ExprError::NotFinite { offset, .. } => *offset,
        }
    }
}

impl Expr {
    /// Every name the expression refers to, in order of appearance (with repeats).
    pub fn names(&self) -> Vec<(&str, usize)> {
        let mut out = Vec::new();
        self.collect_names(&mut out);
        out
    }

    fn collect_names<'a>(&'a self, out: &mut Vec<(&'a str, usize)>) {
        match &self.kind {
            ExprKind::Number(_) => {}
            ExprKind::Name(n) => out.push((n.as_str(), self.span.start)),
            ExprKind::Neg(a) => a.collect_names(out),
            ExprKind::Binary(_, a, b) => {
                a.collect_names(out);
                b.collect_names(out);
            }
        }
    }
}

//! Evaluation of expressions: to a number, or to a linear form in the motions.

use super::{BinOp, Expr, ExprError, ExprKind};

/// What a name stands for during evaluation.
#[derive(Debug, Clone, PartialEq)]
pub enum Symbol {
    /// A parameter (or constant) with its value.
    Value(f64),
    /// The motion variable with this index (a coordinate or an input symbol).
    Variable(usize),
    /// A motion that is a fixed combination of the variables (a body
    /// coordinate in terms of the independent coordinates and the inputs):
    /// one coefficient per variable.
    Form(std::sync::Arc<[f64]>),
}

/// `constant + Σ coeffs[i]·variable_i`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearForm {
    /// The part that does not depend on any motion.
    pub constant: f64,
    /// One coefficient per motion variable.
    pub coeffs: Vec<f64>,
}

/// `constant + Σ c·variable_i` over the terms (i, c), ascending in i: a
/// form's cost is the motions it names, not the model's size.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SparseForm {
    /// The part that does not depend on any motion.
    pub constant: f64,
    /// (variable, coefficient), ascending in variable, each once.
    pub terms: Vec<(usize, f64)>,
}

impl SparseForm {
    /// True when some motion variable has a non-zero coefficient.
    pub fn has_motion(&self) -> bool {
        self.terms.iter().any(|&(_, c)| c != 0.0)
    }

    /// The coefficients over `nvars` variables.
    pub fn dense(&self, nvars: usize) -> LinearForm {
        let mut coeffs = vec![0.0; nvars];
        for &(i, c) in &self.terms {
            coeffs[i] += c;
        }
        LinearForm {
            constant: self.constant,
            coeffs,
        }
    }

    fn scaled(mut self, s: f64) -> Self {
        self.constant *= s;
        self.terms.iter_mut().for_each(|(_, c)| *c *= s);
        self
    }
}

/// Intermediate value: a plain number, or a form that depends on motions.
enum Value {
    Const(f64),
    Lin(SparseForm),
}

impl Expr {
    /// Evaluates an expression that must not depend on motions (a parameter, a
    /// stiffness, a mass…). `src` is the text the expression was parsed from.
    ///
    /// # Errors
    /// Each with the byte offset of the part at fault:
    /// [`ExprError::MotionNotAllowed`] for the first name that `lookup`
    /// makes a motion ([`Symbol::Variable`] or [`Symbol::Form`]), checked
    /// before anything is evaluated; [`ExprError::UnknownName`] for a name
    /// `lookup` does not know; [`ExprError::DivisionByZero`] for a divisor
    /// that evaluates to zero; [`ExprError::NotFinite`] for the first
    /// sub-expression whose value is infinite or NaN (an overflow,
    /// `(-1)^0.5`).
    pub fn eval_constant(
        &self,
        src: &str,
        lookup: &dyn Fn(&str) -> Option<Symbol>,
    ) -> Result<f64, ExprError> {
        if let Some((name, offset)) = self
            .names()
            .into_iter()
            .find(|(n, _)| matches!(lookup(n), Some(Symbol::Variable(_) | Symbol::Form(_))))
        {
            return Err(ExprError::MotionNotAllowed {
                name: name.to_string(),
                offset,
            });
        }
        match self.eval(src, 0, lookup)? {
            Value::Const(v) => Ok(v),
            Value::Lin(f) => Ok(f.constant),
        }
    }

    /// Evaluates an expression that must be linear in `nvars` motion variables.
    ///
    /// # Errors
    /// Each with the byte offset of the part at fault:
    /// [`ExprError::UnknownName`] for a name `lookup` does not know;
    /// [`ExprError::MotionNotAllowed`] for a [`Symbol::Variable`] index not
    /// below `nvars` or a [`Symbol::Form`] without `nvars` coefficients;
    /// [`ExprError::NonLinear`] for a product of two motions, a division by a
    /// motion, or a power with a motion in it (other than `x^1`);
    /// [`ExprError::DivisionByZero`] for a divisor that evaluates to zero;
    /// [`ExprError::NotFinite`] for a sub-expression whose constant or
    /// coefficients are infinite or NaN.
    pub fn eval_linear(
        &self,
        src: &str,
        nvars: usize,
        lookup: &dyn Fn(&str) -> Option<Symbol>,
    ) -> Result<LinearForm, ExprError> {
        Ok(self.eval_sparse(src, nvars, lookup)?.dense(nvars))
    }

    /// As [`Expr::eval_linear`], the coefficients as (variable,
    /// coefficient) terms.
    ///
    /// # Errors
    /// As [`Expr::eval_linear`].
    pub fn eval_sparse(
        &self,
        src: &str,
        nvars: usize,
        lookup: &dyn Fn(&str) -> Option<Symbol>,
    ) -> Result<SparseForm, ExprError> {
        Ok(match self.eval(src, nvars, lookup)? {
            Value::Const(c) => SparseForm {
                constant: c,
                terms: Vec::new(),
            },
            Value::Lin(f) => f,
        })
    }

    fn text<'a>(&self, src: &'a str) -> &'a str {
        src.get(self.span.clone()).unwrap_or(src).trim()
    }

    fn eval(
        &self,
        src: &str,
        nvars: usize,
        lookup: &dyn Fn(&str) -> Option<Symbol>,
    ) -> Result<Value, ExprError> {
        let offset = self.span.start;
        let value = match &self.kind {
            ExprKind::Number(v) => Value::Const(*v),
            ExprKind::Name(name) => match lookup(name) {
                Some(Symbol::Value(v)) => Value::Const(v),
                Some(Symbol::Variable(i)) if i < nvars => Value::Lin(SparseForm {
                    constant: 0.0,
                    terms: vec![(i, 1.0)],
                }),
                Some(Symbol::Form(c)) if c.len() == nvars => Value::Lin(SparseForm {
                    constant: 0.0,
                    terms: c
                        .iter()
                        .copied()
                        .enumerate()
                        .filter(|&(_, v)| v != 0.0)
                        .collect(),
                }),
                Some(Symbol::Variable(_) | Symbol::Form(_)) => {
                    return Err(ExprError::MotionNotAllowed {
                        name: name.clone(),
                        offset,
                    });
                }
                None => {
                    return Err(ExprError::UnknownName {
                        name: name.clone(),
                        offset,
                    });
                }
            },
            ExprKind::Neg(a) => match a.eval(src, nvars, lookup)? {
                Value::Const(v) => Value::Const(-v),
                Value::Lin(f) => Value::Lin(f.scaled(-1.0)),
            },
            ExprKind::Binary(op, a, b) => {
                let (va, vb) = (a.eval(src, nvars, lookup)?, b.eval(src, nvars, lookup)?);
                let nonlinear = || ExprError::NonLinear {
                    term: self.text(src).to_string(),
                    offset,
                };
                match (op, va, vb) {
                    (BinOp::Add, x, y) => add(x, y, 1.0),
                    (BinOp::Sub, x, y) => add(x, y, -1.0),
                    (BinOp::Mul, Value::Const(x), Value::Const(y)) => Value::Const(x * y),
                    (BinOp::Mul, Value::Const(c), Value::Lin(f))
                    | (BinOp::Mul, Value::Lin(f), Value::Const(c)) => Value::Lin(f.scaled(c)),
                    (BinOp::Div, x, Value::Const(d)) => {
                        if d == 0.0 {
                            return Err(ExprError::DivisionByZero {
                                term: self.text(src).to_string(),
                                offset,
                            });
                        }
                        match x {
                            Value::Const(x) => Value::Const(x / d),
                            Value::Lin(f) => Value::Lin(f.scaled(1.0 / d)),
                        }
                    }
                    (BinOp::Pow, Value::Const(x), Value::Const(y)) => Value::Const(x.powf(y)),
                    (BinOp::Pow, Value::Lin(f), Value::Const(1.0)) => Value::Lin(f),
                    _ => return Err(nonlinear()),
                }
            }
        };
        // A form whose motions cancelled, like (z1 - z1), is a plain number.
        let value = match value {
            Value::Lin(f) if !f.has_motion() => Value::Const(f.constant),
            v => v,
        };
        let finite = match &value {
            Value::Const(v) => v.is_finite(),
            Value::Lin(f) => f.constant.is_finite() && f.terms.iter().all(|(_, c)| c.is_finite()),
        };
        if !finite {
            return Err(ExprError::NotFinite {
                term: self.text(src).to_string(),
                offset,
            });
        }
        Ok(value)
    }
}

impl LinearForm {
    /// True when some motion variable has a non-zero coefficient.
    pub fn has_motion(&self) -> bool {
        self.coeffs.iter().any(|&c| c != 0.0)
    }
}

fn add(x: Value, y: Value, sign: f64) -> Value {
    match (x, y) {
        (Value::Const(a), Value::Const(b)) => Value::Const(a + sign * b),
        (Value::Lin(mut f), Value::Const(b)) => {
            f.constant += sign * b;
            Value::Lin(f)
        }
        (Value::Const(a), Value::Lin(f)) => {
            let mut f = f.scaled(sign);
            f.constant += a;
            Value::Lin(f)
        }
        (Value::Lin(f), Value::Lin(g)) => {
            // Merged in order of the variables: a + sign·b where both have one.
            let mut terms = Vec::with_capacity(f.terms.len() + g.terms.len());
            let (mut a, mut b) = (f.terms.iter().peekable(), g.terms.iter().peekable());
            loop {
                let next = match (a.peek(), b.peek()) {
                    (Some(&&(i, x)), Some(&&(j, y))) if i == j => {
                        a.next();
                        b.next();
                        (i, x + sign * y)
                    }
                    (Some(&&(i, x)), Some(&&(j, _))) if i < j => {
                        a.next();
                        (i, x)
                    }
                    (Some(&&(i, x)), None) => {
                        a.next();
                        (i, x)
                    }
                    (_, Some(&&(j, y))) => {
                        b.next();
                        (j, sign * y)
                    }
                    (None, None) => break,
                };
                terms.push(next);
            }
            Value::Lin(SparseForm {
                constant: f.constant + sign * g.constant,
                terms,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::parse;
    use super::*;

    fn env(name: &str) -> Option<Symbol> {
        match name {
            "z1" => Some(Symbol::Variable(0)),
            "th1" => Some(Symbol::Variable(1)),
            "q0" => Some(Symbol::Variable(2)),
            "l1" => Some(Symbol::Value(0.5)),
            "k" => Some(Symbol::Value(4.0)),
            "zero" => Some(Symbol::Value(0.0)),
            _ => None,
        }
    }

    fn lin(text: &str) -> Result<LinearForm, ExprError> {
        parse(text).unwrap().eval_linear(text, 3, &env)
    }

    #[test]
    fn collects_coefficients() {
        let f = lin("z1 + l1*th1 - q0").unwrap();
        assert_eq!(f.coeffs, [1.0, 0.5, -1.0]);
        let f = lin("-(z1 - 2*th1)/k + th1*l1^2").unwrap();
        assert_eq!(f.coeffs, [-0.25, 0.75, 0.0]);
        assert_eq!(f.constant, 0.0);
        assert_eq!(lin("(z1)^1").unwrap().coeffs, [1.0, 0.0, 0.0]);
    }

    #[test]
    fn names_the_non_linear_term() {
        match lin("z1 + l1 * th1 * z1") {
            Err(ExprError::NonLinear { term, offset }) => {
                assert_eq!(term, "l1 * th1 * z1");
                assert_eq!(offset, 5);
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(lin("z1^2"), Err(ExprError::NonLinear { .. })));
        assert!(matches!(lin("k / th1"), Err(ExprError::NonLinear { .. })));
        assert!(matches!(lin("2^z1"), Err(ExprError::NonLinear { .. })));
        // Motions that cancel leave a number, which may multiply a motion.
        assert_eq!(lin("(z1 - z1) * th1 + q0").unwrap().coeffs, [0.0, 0.0, 1.0]);
    }

    #[test]
    fn reports_unknown_names_zero_division_and_overflow() {
        assert!(
            matches!(lin("z2"), Err(ExprError::UnknownName { name, offset: 0 }) if name == "z2")
        );
        assert!(matches!(
            lin("z1/zero"),
            Err(ExprError::DivisionByZero { .. })
        ));
        assert!(matches!(lin("10^400"), Err(ExprError::NotFinite { .. })));
        assert!(matches!(lin("(-1)^0.5"), Err(ExprError::NotFinite { .. })));
    }

    #[test]
    fn constants_refuse_motions() {
        let text = "k * 2 + z1";
        let e = parse(text).unwrap();
        assert!(matches!(
            e.eval_constant(text, &env),
            Err(ExprError::MotionNotAllowed { name, offset: 8 }) if name == "z1"
        ));
        assert_eq!(parse("k*l1").unwrap().eval_constant("k*l1", &env), Ok(2.0));
    }
}

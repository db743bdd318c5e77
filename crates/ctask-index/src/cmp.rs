//! The comparison operators of a measure with a number (`distance(a, b) < 0.08`): one type
//! for the syntax tree, the checked model and the runtime conditions, so that no layer
//! translates one spelling of `<` into another.

/// `<`, `<=`, `>` or `>=`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CmpOp {
    Lt,
    Le,
    Gt,
    Ge,
}

impl CmpOp {
    pub const ALL: [CmpOp; 4] = [CmpOp::Lt, CmpOp::Le, CmpOp::Gt, CmpOp::Ge];

    /// The operator for `<`, `<=`, `>` or `>=`.
    pub fn by_symbol(symbol: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|o| o.symbol() == symbol)
    }

    pub fn symbol(self) -> &'static str {
        match self {
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Gt => ">",
            CmpOp::Ge => ">=",
        }
    }

    /// `a OP b`; false whenever either side is not a number.
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            CmpOp::Lt => a < b,
            CmpOp::Le => a <= b,
            CmpOp::Gt => a > b,
            CmpOp::Ge => a >= b,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symbols_round_trip() {
        for o in CmpOp::ALL {
            assert_eq!(CmpOp::by_symbol(o.symbol()), Some(o));
        }
        assert_eq!(CmpOp::by_symbol("=="), None);
    }

    #[test]
    fn not_a_number_compares_false() {
        for o in CmpOp::ALL {
            assert!(!o.holds(f64::NAN, 1.0));
            assert!(!o.holds(1.0, f64::NAN));
        }
        assert!(CmpOp::Le.holds(1.0, 1.0) && !CmpOp::Lt.holds(1.0, 1.0));
        assert!(CmpOp::Ge.holds(2.0, 1.0) && !CmpOp::Gt.holds(1.0, 1.0));
    }
}

//! The state validity checker: the only place geometry (or any other notion of "allowed")
//! enters the planners.

/// Decides whether a state is allowed. `&mut self` so that a checker can keep scratch
/// buffers (forward kinematics, collision boxes) and stay allocation-free.
pub trait ValidityChecker {
    fn is_valid(&mut self, state: &[f64]) -> bool;
}

/// A checker from a closure (tests, simple geometric predicates).
pub struct FnChecker<F: FnMut(&[f64]) -> bool>(pub F);

impl<F: FnMut(&[f64]) -> bool> ValidityChecker for FnChecker<F> {
    #[inline]
    fn is_valid(&mut self, state: &[f64]) -> bool {
        (self.0)(state)
    }
}

impl<F: FnMut(&[f64]) -> bool> std::fmt::Debug for FnChecker<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("FnChecker")
    }
}

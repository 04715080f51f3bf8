//! First-order form `y' = f(t, y)` and the automatic view of a second-order system.

use crate::system::SecondOrderSystem;

/// A system in first-order form `y' = f(t, y)`, as used by RK4 and DOPRI5.
pub trait FirstOrderSystem {
    /// Length of `y`.
    fn dim(&self) -> usize;
    /// Writes `f(t, y)` into `dydt`.
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]);
}

/// First-order view `y = [q, v]`, `y' = [v, a(t, q, v)]` of a second-order system.
pub struct FirstOrderView<'a, S: ?Sized> {
    /// The wrapped second-order system.
    pub system: &'a mut S,
}

impl<'a, S: SecondOrderSystem + ?Sized> FirstOrderView<'a, S> {
    /// Wraps a second-order system.
    pub fn new(system: &'a mut S) -> Self {
        Self { system }
    }
}

impl<S: SecondOrderSystem + ?Sized> FirstOrderSystem for FirstOrderView<'_, S> {
    fn dim(&self) -> usize {
        2 * self.system.dof()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let n = self.system.dof();
        let (q, v) = y.split_at(n);
        let (dq, dv) = dydt.split_at_mut(n);
        dq.copy_from_slice(v);
        self.system.acceleration(t, q, v, dv);
    }
}

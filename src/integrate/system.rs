//! The systems the integrators advance: [`OdeSystem`] and [`SecondOrderSystem`].

/// A first-order system `dx/dt = f(t, x)`.
pub trait OdeSystem {
    /// The error the system's evaluations can fail with.
    type Error: std::error::Error + Send + Sync + 'static;

    /// State dimension.
    fn dim(&self) -> usize;

    /// Writes `f(t, x)` into `dxdt` (both slices have length [`dim`](Self::dim)).
    ///
    /// `dxdt` holds arbitrary values on entry; every entry must be written.
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), Self::Error>;

    /// Hook called after each accepted step with the new time and state. It may modify
    /// the state in place (e.g. project positions back onto the constraint manifold or
    /// switch coordinate chart) or change the system's own mode.
    ///
    /// Return `Ok(true)` whenever the state was changed *or* the right-hand side is no
    /// longer the function used for the step just taken (a chart switch or a new
    /// control input); integrators then discard cached derivatives (FSAL stage) and
    /// their dense output beyond the current instant. The default does nothing.
    fn after_step(&mut self, _t: f64, _x: &mut [f64]) -> Result<bool, Self::Error> {
        Ok(false)
    }
}

/// A second-order system whose state is `x = [p; v]` with `p` and `v` of length
/// [`n_pos`](Self::n_pos), so that [`OdeSystem::dim`] `== 2 * n_pos`, and whose
/// [`OdeSystem::rhs`] writes `[v; a(t, p, v)]`.
pub trait SecondOrderSystem: OdeSystem {
    /// Number of position (and of velocity) coordinates.
    fn n_pos(&self) -> usize;
}

impl<S: OdeSystem + ?Sized> OdeSystem for &mut S {
    type Error = S::Error;
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), Self::Error> {
        (**self).rhs(t, x, dxdt)
    }
    fn after_step(&mut self, t: f64, x: &mut [f64]) -> Result<bool, Self::Error> {
        (**self).after_step(t, x)
    }
}

impl<S: SecondOrderSystem + ?Sized> SecondOrderSystem for &mut S {
    fn n_pos(&self) -> usize {
        (**self).n_pos()
    }
}

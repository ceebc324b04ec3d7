//! One solver, then another: the second solves from the same start when the first ends without
//! a solution (its status not a success), and its solution is returned, naming it in
//! [`crate::nlp::BackendStatus::backend`]. For the native interior-point method followed by
//! Ipopt (where the native line search and restoration phase fail, Ipopt's may not).

use crate::nlp::{Nlp, NlpSolution, NlpSolver, SolveError, SolveMonitor, SolveStatus, StartPoint};

/// `first`, then `then` when `first` fails ([`NlpSolver`]).
pub struct Fallback {
    first: Box<dyn NlpSolver>,
    then: Box<dyn NlpSolver>,
    name: &'static str,
}

impl Fallback {
    /// `first`, then `then`; `name` for messages (e.g. `native, then Ipopt`).
    pub fn new(first: Box<dyn NlpSolver>, then: Box<dyn NlpSolver>, name: &'static str) -> Self {
        Self { first, then, name }
    }
}

impl NlpSolver for Fallback {
    fn name(&self) -> &'static str {
        self.name
    }

    /// The first solver's solution when it succeeds (or was cancelled); otherwise the second
    /// one's from the same start, with the first one's iterations, log and time added.
    fn solve_monitored(
        &self,
        nlp: &Nlp,
        start: &StartPoint,
        monitor: &mut dyn SolveMonitor,
    ) -> Result<NlpSolution, SolveError> {
        let first = self.first.solve_monitored(nlp, start, monitor)?;
        if first.status.is_success() || first.status == SolveStatus::Cancelled {
            return Ok(first);
        }
        let mut second = self.then.solve_monitored(nlp, start, monitor)?;
        second.iterations += first.iterations;
        let mut log = first.log;
        log.append(&mut second.log);
        second.log = log;
        let (a, b) = (&first.timing, &mut second.timing);
        b.total_seconds += a.total_seconds;
        b.backend_seconds += a.backend_seconds;
        b.callback_seconds += a.callback_seconds;
        b.linear_factorizations.calls += a.linear_factorizations.calls;
        b.linear_factorizations.seconds += a.linear_factorizations.seconds;
        b.linear_solves.calls += a.linear_solves.calls;
        b.linear_solves.seconds += a.linear_solves.seconds;
        Ok(second)
    }
}

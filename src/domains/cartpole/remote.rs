//! CartPole on an external simulator ([`crate::domains::external`]): the same
//! [`Environment`] as the built-in one, so an agent cannot tell which it runs on.
//!
//! Encoding: `reset` sends the novelty's changed constants as absolute values
//! (`{"length": 2.0}`, scale factors resolved against the preset's physics here, so the
//! simulator never needs to know the baseline); `step` sends gymnasium's action index
//! (`[0]` left, `[1]` right); an observation is the four numbers (x, ẋ, θ, θ̇).
//!
//! Invariant: a reply with other than four values is an [`EnvError::ObservationSize`];
//! every protocol failure is an [`EnvError::External`] carrying its reason.

use super::dynamics::Physics;
use super::env::{Action, EnvError, Environment, Novelty, Observation, Step};
use crate::domains::external::{ExternalSim, Reply};
use std::collections::BTreeMap;

/// CartPole behind a process.
#[derive(Debug)]
pub struct RemoteCartPole {
    sim: ExternalSim,
    base: Physics,
}

impl RemoteCartPole {
    /// Wrap a started simulator whose constants before any novelty are `base` (the
    /// preset's physics; used only to resolve scale factors).
    pub fn new(sim: ExternalSim, base: Physics) -> RemoteCartPole {
        RemoteCartPole { sim, base }
    }

    fn observation(reply: &Reply) -> Result<Observation, EnvError> {
        match <[f64; 4]>::try_from(reply.obs.as_slice()) {
            Ok(a) => Ok(Observation(a)),
            Err(_) => Err(EnvError::ObservationSize {
                got: reply.obs.len(),
            }),
        }
    }
}

impl Environment for RemoteCartPole {
    fn reset(&mut self, seed: u64, novelty: &Novelty) -> Result<Observation, EnvError> {
        let values: BTreeMap<String, f64> = novelty
            .resolve(&self.base)?
            .into_iter()
            .map(|(c, v)| (c.name().to_string(), v))
            .collect();
        let reply = self.sim.reset(seed, &values)?;
        RemoteCartPole::observation(&reply)
    }

    fn step(&mut self, action: Action) -> Result<Step, EnvError> {
        let reply = self.sim.step(&[f64::from(action.index())])?;
        Ok(Step {
            observation: RemoteCartPole::observation(&reply)?,
            done: reply.done,
        })
    }
}

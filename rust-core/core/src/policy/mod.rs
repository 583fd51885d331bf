//! The reinforcement-learned animation controller (paper §3.2.2-3.2.3): the MDP, training with
//! equation (5), the policy file, the run-time lookup and the evaluation against baselines.

pub mod command;
mod default_policy;
pub mod environment;
pub mod evaluation;
pub mod fingerprint;
pub mod hyperparameters;
pub mod lookup;
pub mod mdp;
pub mod policy_file;
pub mod q_table;
pub mod trainer;

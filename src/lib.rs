//! lagrange: a terminal study tool and answer checker for classical mechanics.
pub mod physics;
pub mod rng;
pub mod answer;
pub mod course;
pub mod progress;
pub mod cli;
pub mod text;
pub mod tui;

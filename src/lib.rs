//! lagrange: a terminal study tool and answer checker for classical mechanics.
#![forbid(unsafe_code)]
pub mod answer;
pub mod cli;
pub mod clock;
pub mod course;
pub mod expr;
pub mod files;
pub mod grade;
pub mod json;
pub mod lab;
pub mod models;
pub mod numbers;
pub mod physics;
pub mod plot;
pub mod plots;
pub mod progress;
pub mod review;
pub mod rng;
pub mod text;
pub mod tui;

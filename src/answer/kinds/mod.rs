//! One module per answer kind. Each holds its spec (the fields files give) and implements
//! [`super::Kind`]: reading the answer, the reference shape, the comparison, the feedback.

pub mod choice;
pub mod direction;
pub mod equations;
pub mod formula;
pub mod hamilton_jacobi;
pub mod hamiltonian;
pub mod index;
pub mod lagrangian;
pub mod list;
pub mod matrix;
pub mod number;
pub mod set;
pub mod vector;

/// Lengths a list, vector, direction or set may have.
pub(crate) fn check_length(length: usize) -> Vec<String> {
    if length == 0 || length > 16 {
        vec![format!("answer length {length} must be between 1 and 16")]
    } else {
        Vec::new()
    }
}

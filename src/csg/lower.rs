//! Lowering (placeholder, filled in by the tree work).
use super::Tree;

#[derive(Debug, Clone, PartialEq)]
pub struct LoweredTree;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("lowering failed")]
pub struct LowerError;

pub fn lower(_t: &Tree) -> Result<LoweredTree, LowerError> {
    Ok(LoweredTree)
}

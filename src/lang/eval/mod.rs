//! Evaluator (placeholder).
use std::rc::Rc;

#[derive(Debug)]
pub struct Frame;

pub type Env = Rc<Frame>;

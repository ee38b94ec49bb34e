//! Context frames: where names live while a program runs (OpenSCAD's `Context`s).
//!
//! A [`Frame`] holds the variables bound in one scope, the function and module definitions
//! of that scope, and, for a user-module call, the caller's child block. Ordinary names
//! are looked up lexically through `parent`; `$` names dynamically, through the
//! evaluator's stack of live frames. Knows nothing of geometry.

use crate::lang::ast::{Program, Scope};
use crate::lang::value::Value;
use std::cell::RefCell;
use std::rc::Rc;

/// A shared reference to a frame; closures keep theirs alive.
pub type Env = Rc<Frame>;

/// The child block a user module was called with, to be instantiated by `children()`.
#[derive(Debug)]
pub struct ModuleCall {
    pub name: Rc<str>,
    pub children: Rc<Scope>,
    /// The caller's frame: the child block's names resolve there.
    pub caller: Env,
}

#[derive(Debug, Default)]
pub struct Frame {
    pub parent: Option<Env>,
    pub(crate) vars: RefCell<Vec<(Rc<str>, Value)>>,
    /// Definitions visible in this frame (functions and modules of its scope).
    pub scope: Option<Rc<Scope>>,
    /// Set for the frame of a user-module call.
    pub module: Option<ModuleCall>,
    /// Libraries `use`d by the file whose top-level frame this is.
    pub uses: Vec<Rc<Program>>,
    /// True for the top-level frame of a file read as OpenSCAD's `.csg` export, where the
    /// unknown identifiers `inf` and `nan` mean the IEEE values.
    pub csg_file: bool,
}

impl Frame {
    pub fn child(parent: &Env) -> Frame {
        Frame {
            parent: Some(parent.clone()),
            csg_file: parent.csg_file,
            ..Frame::default()
        }
    }

    pub fn with_scope(parent: &Env, scope: &Rc<Scope>) -> Frame {
        Frame {
            scope: Some(scope.clone()),
            ..Frame::child(parent)
        }
    }

    /// Binds (or rebinds) a name in this frame.
    pub fn set(&self, name: &Rc<str>, value: Value) {
        let mut vars = self.vars.borrow_mut();
        if let Some(slot) = vars.iter_mut().find(|(n, _)| n == name) {
            slot.1 = value;
        } else {
            vars.push((name.clone(), value));
        }
    }

    /// The value bound to `name` in this frame only.
    pub fn get_local(&self, name: &str) -> Option<Value> {
        self.vars
            .borrow()
            .iter()
            .find(|(n, _)| &**n == name)
            .map(|(_, v)| v.clone())
    }

    pub fn has_local(&self, name: &str) -> bool {
        self.vars.borrow().iter().any(|(n, _)| &**n == name)
    }

    /// Every binding of this frame, in binding order.
    pub fn vars_snapshot(&self) -> Vec<(Rc<str>, Value)> {
        self.vars.borrow().clone()
    }

    /// The `$` variables bound in this frame (copied into a function's body frame).
    pub fn special_vars(&self) -> Vec<(Rc<str>, Value)> {
        self.vars
            .borrow()
            .iter()
            .filter(|(n, _)| is_special(n))
            .cloned()
            .collect()
    }

    /// Lexical lookup through the parent chain.
    pub fn lookup(self: &Env, name: &str) -> Option<Value> {
        let mut frame = Some(self);
        while let Some(f) = frame {
            if let Some(v) = f.get_local(name) {
                return Some(v);
            }
            frame = f.parent.as_ref();
        }
        None
    }

    /// The nearest enclosing user-module call, walking the lexical chain.
    // The lifetime cannot be elided with a `self: &Rc<Self>` receiver.
    #[allow(clippy::needless_lifetimes)]
    pub fn enclosing_module<'a>(self: &'a Env) -> Option<&'a ModuleCall> {
        let mut frame = Some(self);
        while let Some(f) = frame {
            if let Some(m) = &f.module {
                return Some(m);
            }
            frame = f.parent.as_ref();
        }
        None
    }

    #[allow(clippy::needless_lifetimes)]
    pub fn ancestors<'a>(self: &'a Env) -> impl Iterator<Item = &'a Env> {
        std::iter::successors(Some(self), |f| f.parent.as_ref())
    }
}

/// `$`-names are dynamically scoped, except `$children`, which is lexical.
pub fn is_special(name: &str) -> bool {
    name.starts_with('$') && name != "$children"
}

//! Reading the evaluated arguments of `light(...)`, `camera(...)` and the `$` material
//! attributes: by name only, each value checked for its type and range, every error with
//! the span of the argument and the form that was expected.

use super::SceneError;
use crate::csg::{AttrValue, SceneArg, SceneStatement};
use crate::span::Span;
use glam::DVec3;

/// A value as the model would echo it, for messages.
pub(crate) fn show(v: &AttrValue) -> String {
    match v {
        AttrValue::Undef => "undef".into(),
        AttrValue::Bool(b) => b.to_string(),
        AttrValue::Number(x) => crate::numfmt::echo(*x),
        AttrValue::Str(s) => format!("{s:?}"),
        AttrValue::List(items) => {
            let parts: Vec<String> = items.iter().map(show).collect();
            format!("[{}]", parts.join(", "))
        }
    }
}

/// `a, b or c` with each name in backquotes.
pub(crate) fn one_of<S: AsRef<str>>(names: &[S]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{}`", n.as_ref())).collect();
    match quoted.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => quoted.join(""),
    }
}

/// `"a", "b" or "c"`: string values, as the model writes them.
pub(crate) fn quoted_list(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    match quoted.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => quoted.join(""),
    }
}

/// The named arguments of a statement, each allowed and given once; explicit `undef`
/// values count as not given.
pub(crate) struct Args<'a> {
    what: String,
    span: Span,
    args: Vec<&'a SceneArg>,
}

impl<'a> Args<'a> {
    /// `what` names the statement in messages, e.g. `light(type = "spot")`.
    pub(crate) fn new(
        statement: &'a SceneStatement,
        what: String,
        allowed: &[&str],
    ) -> Result<Args<'a>, SceneError> {
        let mut args: Vec<&SceneArg> = Vec::new();
        for a in &statement.args {
            let Some(name) = a.name.as_deref() else {
                return Err(
                    SceneError::new(format!("{what} takes named arguments only"), a.span).help(
                        format!(
                            "write `name = value`; the arguments are {}",
                            one_of(allowed)
                        ),
                    ),
                );
            };
            if !allowed.contains(&name) {
                return Err(
                    SceneError::new(format!("{what} has no argument `{name}`"), a.span)
                        .help(format!("its arguments are {}", one_of(allowed))),
                );
            }
            if args.iter().any(|b| b.name.as_deref() == Some(name)) {
                return Err(SceneError::new(
                    format!("`{name}` is given twice to {what}"),
                    a.span,
                ));
            }
            if !matches!(a.value, AttrValue::Undef) {
                args.push(a);
            }
        }
        Ok(Args {
            what,
            span: statement.span,
            args,
        })
    }

    pub(crate) fn what(&self) -> &str {
        &self.what
    }

    /// The whole statement.
    pub(crate) fn span(&self) -> Span {
        self.span
    }

    pub(crate) fn get(&self, name: &str) -> Option<&'a SceneArg> {
        self.args
            .iter()
            .find(|a| a.name.as_deref() == Some(name))
            .copied()
    }

    /// A required argument; `form` is what to write, e.g. `[x, y, z]`.
    pub(crate) fn require(&self, name: &str, form: &str) -> Result<&'a SceneArg, SceneError> {
        self.get(name).ok_or_else(|| {
            SceneError::new(format!("{} needs `{name}`", self.what), self.span)
                .help(format!("add `{name} = {form}`"))
        })
    }

    fn bad(&self, arg: &SceneArg, expected: &str) -> SceneError {
        bad_value(&self.what, arg, expected)
    }

    pub(crate) fn point(&self, arg: &SceneArg) -> Result<DVec3, SceneError> {
        vec3(&arg.value).ok_or_else(|| self.bad(arg, "a point [x, y, z] of finite numbers"))
    }

    /// A non-zero vector.
    pub(crate) fn direction(&self, arg: &SceneArg) -> Result<DVec3, SceneError> {
        vec3(&arg.value)
            .filter(|v| *v != DVec3::ZERO)
            .ok_or_else(|| self.bad(arg, "a non-zero vector [x, y, z] of finite numbers"))
    }

    /// A finite number in `range` (written out for the message).
    pub(crate) fn number(
        &self,
        arg: &SceneArg,
        ok: impl Fn(f64) -> bool,
        expected: &str,
    ) -> Result<f64, SceneError> {
        number(&arg.value)
            .filter(|x| ok(*x))
            .ok_or_else(|| self.bad(arg, expected))
    }

    pub(crate) fn boolean(&self, arg: &SceneArg) -> Result<bool, SceneError> {
        match arg.value {
            AttrValue::Bool(b) => Ok(b),
            _ => Err(self.bad(arg, "true or false")),
        }
    }

    /// An RGB colour with components ≥ 0 (not limited to 1: it scales an emission).
    pub(crate) fn scale_rgb(&self, arg: &SceneArg) -> Result<DVec3, SceneError> {
        vec3(&arg.value)
            .filter(|c| c.min_element() >= 0.0)
            .ok_or_else(|| self.bad(arg, "a colour [r, g, b] of numbers ≥ 0"))
    }
}

/// "`power` of light() must be …, got …" at the argument.
pub(crate) fn bad_value(what: &str, arg: &SceneArg, expected: &str) -> SceneError {
    SceneError::new(
        format!(
            "`{}` of {what} must be {expected}, got {}",
            arg.name.as_deref().unwrap_or("?"),
            show(&arg.value)
        ),
        arg.span,
    )
}

pub(crate) fn number(v: &AttrValue) -> Option<f64> {
    match v {
        AttrValue::Number(x) if x.is_finite() => Some(*x),
        _ => None,
    }
}

/// Exactly three finite numbers.
pub(crate) fn vec3(v: &AttrValue) -> Option<DVec3> {
    match v {
        AttrValue::List(items) if items.len() == 3 => Some(DVec3::new(
            number(&items[0])?,
            number(&items[1])?,
            number(&items[2])?,
        )),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_and_values_read_as_the_model_writes_them() {
        assert_eq!(one_of(&["a"]), "`a`");
        assert_eq!(one_of(&["a", "b", "c"]), "`a`, `b` or `c`");
        assert_eq!(quoted_list(&["x", "y"]), "\"x\" or \"y\"");
        let v = AttrValue::List(vec![AttrValue::Number(0.5), AttrValue::Str("q".into())]);
        assert_eq!(show(&v), "[0.5, \"q\"]");
        assert_eq!(vec3(&v), None);
        let inf = AttrValue::List(vec![AttrValue::Number(f64::INFINITY); 3]);
        assert_eq!(vec3(&inf), None, "only finite numbers");
    }
}

//! A reader over one libconfig group: looks keys up, and reports the keys nobody asked for.
//!
//! Every key a loader asks for, present or not, becomes a "known" key of the group, so the
//! unknown-key error can suggest the closest known one. It knows no scene keys itself.

use super::diags::Diags;
use super::suggest;
use super::values;
use crate::config::{Setting, Settings, Span, Value, ValueKind};

/// The settings of one group, with a record of which ones were read.
pub struct Group<'a> {
    /// What the group describes, for messages: "camera", "sphere", "Metal material".
    what: String,
    /// The span of the group's value (its braces), where a missing key is reported.
    span: Span,
    settings: Settings<'a>,
    used: Vec<bool>,
    known: Vec<&'static str>,
}

impl<'a> Group<'a> {
    /// Reads `value` as a group, or records a type error and returns `None`.
    pub fn of(value: &Value<'a>, what: impl Into<String>, d: &mut Diags) -> Option<Self> {
        let what = what.into();
        match &value.kind {
            ValueKind::Group(settings) => Some(Group {
                what,
                span: value.span,
                settings: *settings,
                used: vec![false; settings.len()],
                known: Vec::new(),
            }),
            _ => {
                d.error(
                    value.span,
                    format!(
                        "{what} must be a group {{ ... }}, found {}",
                        values::a(value)
                    ),
                    format!("expected a group, found {}", values::a(value)),
                );
                None
            }
        }
    }

    /// What the group describes, as given to `of`.
    pub fn what(&self) -> &str {
        &self.what
    }

    /// Renames what the group describes, once its reader knows more (a material, once its
    /// name is read).
    pub fn rename(&mut self, what: impl Into<String>) {
        self.what = what.into();
    }

    /// The span of the group's braces.
    pub fn span(&self) -> Span {
        self.span
    }

    /// The span of the group's opening brace alone, where diagnostics about the group as a
    /// whole point: a group can span many lines.
    pub fn brace(&self) -> Span {
        Span::new(
            self.span.start,
            self.span.start.saturating_add(1).min(self.span.end),
        )
    }

    /// The setting named `key`, if present; either way `key` becomes a known key.
    pub fn setting(&mut self, key: &'static str) -> Option<Setting<'a>> {
        if !self.known.contains(&key) {
            self.known.push(key);
        }
        let index = self.settings.iter().position(|s| s.name == key)?;
        self.used[index] = true;
        self.settings.get(index)
    }

    /// The value of `key`, if present.
    pub fn get(&mut self, key: &'static str) -> Option<Value<'a>> {
        self.setting(key).map(|s| s.value)
    }

    /// The value of `key`, or an error at the group saying it is missing.
    pub fn require(&mut self, key: &'static str, d: &mut Diags) -> Option<Value<'a>> {
        let value = self.get(key);
        if value.is_none() {
            // The caret goes under the opening brace alone: a group can span many lines.
            let brace = Span::new(
                self.span.start,
                self.span.start.saturating_add(1).min(self.span.end),
            );
            d.error(
                brace,
                format!("{} is missing `{key}`", self.what),
                format!("`{key}` is required in this group"),
            );
        }
        value
    }

    /// The optional value of `key` read by `read`; `None` when absent or unreadable (the
    /// reader has then recorded why).
    pub fn opt<T>(
        &mut self,
        key: &'static str,
        d: &mut Diags,
        read: impl FnOnce(&Value<'a>, &mut Diags) -> Option<T>,
    ) -> Option<T> {
        self.get(key).and_then(|v| read(&v, d))
    }

    /// The required value of `key` read by `read`; `None` when missing or unreadable, with the
    /// error recorded.
    pub fn req<T>(
        &mut self,
        key: &'static str,
        d: &mut Diags,
        read: impl FnOnce(&Value<'a>, &mut Diags) -> Option<T>,
    ) -> Option<T> {
        self.require(key, d).and_then(|v| read(&v, d))
    }

    /// Reports every setting of the group that was never asked for, with a suggestion among the
    /// keys that were.
    pub fn finish(self, d: &mut Diags) {
        for (setting, used) in self.settings.iter().zip(&self.used) {
            if !used {
                unknown_key(&setting, &self.what, &self.known, d);
            }
        }
    }
}

/// Records the error for a key that is not one of `known` in the group that holds it.
pub fn unknown_key(setting: &Setting, what: &str, known: &[&'static str], d: &mut Diags) {
    let mut diagnostic = crate::config::Diagnostic::error(
        setting.name_span,
        format!("unknown key `{}` in {what}", setting.name),
    )
    .with_label("unknown key".to_string());
    diagnostic = match suggest::closest(setting.name, known) {
        Some(close) => diagnostic.with_note(format!("did you mean `{close}`?")),
        None if known.is_empty() => diagnostic.with_note(format!("{what} takes no keys")),
        None => diagnostic.with_note(format!("known keys here: {}", quoted_list(known))),
    };
    d.push_error(diagnostic);
}

/// `a`, `b`, `c` for messages.
pub fn quoted_list(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

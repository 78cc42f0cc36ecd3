//! The diagnostics a load collects: every error and warning found, in the order found.
//!
//! Loading goes on after an error so that one run reports as many mistakes as it can; the load
//! fails at the end if any error was collected.

use crate::config::{Diagnostic, Location, Sources, Span};
use crate::scene::ImageId;

/// The errors and warnings of one load, and the sources that locate them.
pub struct Diags<'s> {
    pub errors: Vec<Diagnostic>,
    pub warnings: Vec<Diagnostic>,
    /// The image files the scene's textures name, read after the sections (`images`).
    pub images: Vec<ImageRequest>,
    sources: &'s Sources,
}

/// An image file named by a texture: the path as written, the file that names it, and where;
/// or an image a model file's material brought, read already.
#[derive(Debug, Clone)]
pub struct ImageRequest {
    pub file: String,
    pub from: String,
    pub span: Span,
    pub loaded: Option<crate::scene::Image>,
}

impl<'s> Diags<'s> {
    pub fn new(sources: &'s Sources) -> Self {
        Diags {
            errors: Vec::new(),
            warnings: Vec::new(),
            images: Vec::new(),
            sources,
        }
    }

    /// Records an error at `span` with a short `label` under the caret.
    pub fn error(&mut self, span: Span, message: impl Into<String>, label: impl Into<String>) {
        self.push_error(Diagnostic::error(span, message.into()).with_label(label.into()));
    }

    /// Records an error built by the caller (with notes).
    pub fn push_error(&mut self, diagnostic: Diagnostic) {
        self.errors.push(diagnostic);
    }

    /// Records a warning at `span` with a short `label` and one explaining `note`.
    pub fn warn(
        &mut self,
        span: Span,
        message: impl Into<String>,
        label: impl Into<String>,
        note: impl Into<String>,
    ) {
        self.warnings.push(
            Diagnostic::warning(span, message.into())
                .with_label(label.into())
                .with_note(note.into()),
        );
    }

    /// Where a span starts, as "file:line:column", for notes that point to a second place.
    pub fn place(&self, span: Span) -> String {
        let Location { file, line, column } = self.sources.location(span);
        format!("{file}:{line}:{column}")
    }

    /// The name of the file a span was written in, as its resolver named it.
    pub fn file_of(&self, span: Span) -> String {
        self.sources.location(span).file
    }

    /// The image a texture names as `file` at `span`: one id per file as written from one
    /// scene file, read later by `images::read_images`.
    pub fn request_image(&mut self, file: String, span: Span) -> ImageId {
        let from = self.file_of(span);
        let known = self
            .images
            .iter()
            .position(|r| r.file == file && r.from == from);
        let index = known.unwrap_or_else(|| {
            self.images.push(ImageRequest {
                file,
                from,
                span,
                loaded: None,
            });
            self.images.len() - 1
        });
        ImageId(index as u32)
    }

    /// An image read already (a model's texture), named by the entry at `span`.
    pub fn add_loaded_image(&mut self, image: crate::scene::Image, span: Span) -> ImageId {
        self.images.push(ImageRequest {
            file: image.name.clone(),
            from: self.file_of(span),
            span,
            loaded: Some(image),
        });
        ImageId(self.images.len() as u32 - 1)
    }

    /// The number of errors recorded so far, to tell whether a part read cleanly.
    pub fn error_count(&self) -> usize {
        self.errors.len()
    }
}

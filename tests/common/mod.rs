//! What the facade's error-catalogue tests share: the check that a message names what it must and
//! appears verbatim in `docs/errors.md`.

/// Asserts that `message` mentions every `names` and appears verbatim in `docs/errors.md`.
pub fn documented(message: &str, names: &[&str]) {
    for n in names {
        assert!(
            message.contains(n),
            "message `{message}` does not name `{n}`"
        );
    }
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/errors.md"))
        .expect("docs/errors.md");
    assert!(
        doc.contains(message),
        "docs/errors.md does not show the message as printed:\n{message}"
    );
}

"""Sphinx extension: include each JavaScript file or inline script once per page.

sphinx-thebe (loaded by Jupyter Book even with thebe off) adds its inline configuration
script on every ``env-before-read-docs`` event; when the environment is read twice the page
declares ``const THEBE_JS_URL`` twice and the browser throws "Identifier 'THEBE_JS_URL' has
already been declared" on every page.  This drops exact duplicates from the page's script
list just before the page is written.

It also gives the theme its colour mode: pydata-sphinx-theme's first inline script sets the
mode to ``localStorage.mode || default_mode``, and with no ``default_mode`` a first visit
logs "Got invalid theme mode: ." as a console error; ``default_mode = "auto"`` (follow the
reader's system setting) is what the theme falls back to anyway.
"""


def _key(script):
    """What the page would render: the file (None for an inline script) and attributes."""
    if isinstance(script, str):                    # older Sphinx: plain file names
        return (script, ())
    attrs = getattr(script, "attributes", {}) or {}
    name = getattr(script, "filename", None) or None          # "" and None: inline
    return (name, tuple(sorted((k, str(v)) for k, v in attrs.items())))


def _dedupe(app, pagename, templatename, context, doctree):
    if not context.get("default_mode"):
        context["default_mode"] = "auto"
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, unique = set(), []
    for script in scripts:
        key = _key(script)
        if key not in seen:
            seen.add(key)
            unique.append(script)
    context["script_files"] = unique


def setup(app):
    app.connect("html-page-context", _dedupe, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

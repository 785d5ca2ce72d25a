"""drillsim's exceptions: the host's config, plugin and run errors as Python classes."""


class ConfigError(ValueError):
    """A study config that `drillsim check` refuses.

    Every problem found is in ``issues`` (a list of dicts with file, line, column, table, key, message and the
    formatted text, as the CLI prints it); ``file``, ``line``, ``column``, ``table``, ``key`` and ``message`` are
    the first one's. ``line`` is 0 for a value a ``set()`` override gave (``file`` then names the override).
    """

    def __init__(self, text, issues=()):
        super().__init__(text)
        self.issues = list(issues)
        first = self.issues[0] if self.issues else {}
        self.file = first.get("file", "")
        self.line = first.get("line", 0)
        self.column = first.get("column", 0)
        self.table = first.get("table", "")
        self.key = first.get("key", "")
        self.message = first.get("message", text)


class PluginError(ValueError):
    """A plugin that cannot be found or loaded (the message names the file, or the nearest valid name)."""


class RunError(RuntimeError):
    """A run that started and failed (the CLI's exit code 3); nothing was published."""

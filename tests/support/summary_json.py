"""summary.json read as flat keys ("case.group.key": value), as the config-comparison tests compare them."""


def flat(d, prefix=""):
    out = {}
    for key, value in d.items():
        if isinstance(value, dict):
            out.update(flat(value, prefix + key + "."))
        else:
            out[prefix + key] = value
    return out

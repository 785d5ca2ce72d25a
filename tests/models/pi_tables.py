# The path-integration solvers' csv tables (OUT/pi/NAME.csv) as {column: values}, for the chapter-against-general
# comparisons of tests/models/bit_rock_path_integration.sh.
import csv
import sys


def table(folder, name):
    rows = list(csv.reader(open(folder + "/pi/" + name + ".csv")))
    return {h.split(" [")[0]: [float(r[i]) for r in rows[1:]] for i, h in enumerate(rows[0])}


def pair(chapter_folder, general_folder, name):
    """Both runs' table `name`, or None (said on stderr) when their columns or lengths differ."""
    chapter, general = table(chapter_folder, name), table(general_folder, name)
    if sorted(chapter) != sorted(general) or any(len(chapter[k]) != len(general[k]) for k in chapter):
        print("%s: columns %s vs the chapter's %s" % (name, sorted(general), sorted(chapter)), file=sys.stderr)
        return None
    return chapter, general


def chapter_tables(chapter_folder, general_folder):
    """(name, axis, chapter, general) of pi/marked_points (axis None), pi/marginal_x and pi/marginal_v, and whether all
    three have the same columns and lengths in both runs (those that do not are left out, said on stderr)."""
    found, complete = [], True
    for name, axis in (("marked_points", None), ("marginal_x", "x"), ("marginal_v", "v")):
        tables = pair(chapter_folder, general_folder, name)
        if tables is None:
            complete = False
        else:
            found.append((name, axis) + tables)
    return found, complete

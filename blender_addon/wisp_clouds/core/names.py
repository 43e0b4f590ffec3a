"""Names of volumes and of the files made from them: the library's one
cleaning rule (wisp_safe_name), as the POV-Ray export applies it."""

from .. import binding

LIMIT = 60  # bytes of a volume name in a df3 file name


def safe_name(name):
    """name as the library cleans it for file names (letters, digits, '-'
    and '_' kept, every other byte '_'), at most LIMIT bytes; "volume"
    when nothing is left."""
    return binding.require().safe_name(name, LIMIT) or "volume"


def preview_prefix(name):
    """The file name prefix of an object's live-preview .vdb files."""
    return safe_name(name) + "_preview_"

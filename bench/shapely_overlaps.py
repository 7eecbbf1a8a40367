"""The pairwise part check shared by bench/nest_check.py and bench/sheet_check.py (Shapely/GEOS,
no code shared with the engine): parts overlapping by more than 1e-9 of the smaller one's area
(round-off of touching edges), and, with a spacing, parts closer than spacing - distance_tol."""
import warnings

from shapely.strtree import STRtree

warnings.simplefilter("ignore")


def overlap_problems(parts, spacing, distance_tol):
    """Yields (a, b, overlap_area, distance) for each pair that overlaps or breaks the spacing,
    and returns nothing else; distance is None for an overlapping pair."""
    tree = STRtree(parts)
    index = {id(p): k for k, p in enumerate(parts)}
    for a, pa in enumerate(parts):
        for pb in tree.query(pa.buffer(spacing) if spacing > 0 else pa):
            b = index[id(pb)]
            if b <= a:
                continue
            ov = pa.intersection(pb).area
            if ov > 1e-9 * min(pa.area, pb.area):
                yield a, b, ov, None
            elif spacing > 0 and pa.distance(pb) < spacing - distance_tol:
                yield a, b, ov, pa.distance(pb)

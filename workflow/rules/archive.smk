# `snakemake --cores 2 archive`: one citable tar.gz with data, tables, figures, provenance.

from trainbridge.version import __version__ as TB_VERSION

ARCHIVE = f"results/archive/{config['name']}-{TB_VERSION}.tar.gz"


def archive_inputs(wildcards):
    files = {
        "studies": expand("results/studies/{study}.nc", study=STUDIES),
        "tables": expand("results/tables/{study}.csv", study=STUDIES)
        + ["results/tables/table1.csv", "results/tables/table1.md", "results/tables/claims.md"],
        "figures": expand("results/figures/{fig}.{ext}", fig=FIGURES, ext=["pdf", "png"]),
        "points": [point_file(REFERENCE_POINT)],
        "inputs": sorted({config["train"], config["bridge"], *TRAIN_TAGS}),
    }
    if config["archive"]["include_points"]:
        files["points"] = [point_file(p) for p in POINTS.values()]
    return files


rule archive:
    input:
        unpack(archive_inputs),
    output:
        ARCHIVE,
    log:
        "results/logs/archive.log",
    params:
        version=TB_VERSION,
        paper=PAPER,
        figures=FIGURES,
    script:
        "../scripts/archive.py"

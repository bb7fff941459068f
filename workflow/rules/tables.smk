# Table 1 with the derived quantities of section 3; the claims of the paper, confronted.


rule table1:
    input:
        train=config["train"],
        bridge=config["bridge"],
    output:
        csv="results/tables/table1.csv",
        md=report(
            "results/tables/table1.md",
            caption="../report/table1.rst",
            category="Tables",
        ),
    log:
        "results/logs/tables/table1.log",
    params:
        code_version=CODE_VERSION,
    script:
        "../scripts/tables.py"


rule claims:
    input:
        **{s: f"results/studies/{s}.nc" for s in [*CLAIM_STUDIES, *EXTRA_STUDIES]},
    output:
        md=report(
            "results/tables/claims.md",
            caption="../report/claims.rst",
            category="Tables",
        ),
    log:
        "results/logs/tables/claims.log",
    script:
        "../scripts/tables.py"

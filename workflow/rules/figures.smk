# One figure per rule job; one drawing function per figure in workflow/scripts/figures.py.


def figure_inputs(wildcards):
    spec = FIGURES[wildcards.fig]
    inputs = {s: f"results/studies/{s}.nc" for s in spec["studies"]}
    if "point" in spec:
        inputs["point"] = f"results/points/{spec['point']}.nc"
    return inputs


rule figure:
    input:
        unpack(figure_inputs),
    output:
        pdf="results/figures/{fig}.pdf",
        png=report(
            "results/figures/{fig}.png",
            caption="../report/figure.rst",
            category="Figures",
            labels={"figure": "{fig}"},
        ),
    log:
        "results/logs/figures/{fig}.log",
    params:
        caption=lambda w: FIGURES[w.fig]["caption"],
        var=lambda w: FIGURES[w.fig]["var"],
    wildcard_constraints:
        fig="fig[0-9A-Za-z_]+",
    script:
        "../scripts/figures.py"

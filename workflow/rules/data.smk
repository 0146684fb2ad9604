# The real-data part: download the Rodrigues et al. (2021) DJI Matrice 100 dataset (figshare, or
# the offline mirror), parse the 209 flights, and derive the figures and the empirical floor.
# Every rule is thin: rule `foo` runs workflow/scripts/foo.py, which calls sim.data.
# Target of the whole part:  snakemake --cores 2 data
from sim.data.download import dataset_key


# Each dataset configuration downloads into a version folder of its own (RAW/versions/<key>,
# sim.data.download.dataset_key); install_dataset links a verified version into RAW only after
# the download succeeded. Snakemake deletes a job's outputs before it runs, so a download that
# fails (e.g. a corrupt mirror) can only lose its own folder, never the installed copy.
RAW_VERSION = f"{RAW}/versions/{dataset_key(config['dataset'])}"


rule download:
    output:
        parameters=f"{RAW_VERSION}/parameters.csv",
        flights=f"{RAW_VERSION}/flights.zip",
        manifest=f"{RAW_VERSION}/MANIFEST.json",
    params:
        dataset=config["dataset"],
    log:
        f"{LOGS}/data/download.log",
    benchmark:
        f"{LOGS}/benchmarks/download.tsv"
    conda:
        ENV
    script:
        "../scripts/download.py"


rule install_dataset:
    input:
        **rules.download.output,
    output:
        parameters=f"{RAW}/parameters.csv",
        flights=f"{RAW}/flights.zip",
        manifest=f"{RAW}/MANIFEST.json",
    log:
        f"{LOGS}/data/install_dataset.log",
    benchmark:
        f"{LOGS}/benchmarks/install_dataset.tsv"
    conda:
        ENV
    script:
        "../scripts/install_dataset.py"


rule prepare_flights:
    input:
        parameters=rules.install_dataset.output.parameters,
        flights=rules.install_dataset.output.flights,
        manifest=rules.install_dataset.output.manifest,
    output:
        samples=f"{PROCESSED}/flights.parquet",
        summary=f"{PROCESSED}/flight_summary.csv",
    params:
        data={k: config["data"][k] for k in ("phases", "qc", "anemometer")},
    log:
        f"{LOGS}/data/prepare_flights.log",
    benchmark:
        f"{LOGS}/benchmarks/prepare_flights.tsv"
    conda:
        ENV
    script:
        "../scripts/prepare_flights.py"


rule wind_convention:
    input:
        samples=rules.prepare_flights.output.samples,
        summary=rules.prepare_flights.output.summary,
    output:
        json=f"{RESULTS}/data/wind_convention.json",
        png=f"{RESULTS}/data/wind_convention.png",
        svg=f"{RESULTS}/data/wind_convention.svg",
    params:
        data={k: config["data"][k] for k in ("anemometer",)},
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/data/wind_convention.log",
    benchmark:
        f"{LOGS}/benchmarks/wind_convention.tsv"
    conda:
        ENV
    script:
        "../scripts/wind_convention.py"


rule empirical_floor:
    input:
        summary=rules.prepare_flights.output.summary,
    output:
        json=f"{RESULTS}/data/empirical_floor.json",
        flights=f"{RESULTS}/data/empirical_floor_flights.csv",
    params:
        floor=config["data"]["floor"],
    log:
        f"{LOGS}/data/empirical_floor.log",
    benchmark:
        f"{LOGS}/benchmarks/empirical_floor.tsv"
    conda:
        ENV
    script:
        "../scripts/empirical_floor.py"


rule data_figures:
    input:
        samples=rules.prepare_flights.output.samples,
        summary=rules.prepare_flights.output.summary,
    output:
        energy_png=f"{RESULTS}/data/figures/flight_energy_vs_speed.png",
        energy_svg=f"{RESULTS}/data/figures/flight_energy_vs_speed.svg",
        series_png=f"{RESULTS}/data/figures/example_flights.png",
        series_svg=f"{RESULTS}/data/figures/example_flights.svg",
        map_png=f"{RESULTS}/data/figures/route_map.png",
        map_svg=f"{RESULTS}/data/figures/route_map.svg",
    params:
        data={k: config["data"][k] for k in ("example_flights",)},
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/data/data_figures.log",
    benchmark:
        f"{LOGS}/benchmarks/data_figures.tsv"
    conda:
        ENV
    script:
        "../scripts/data_figures.py"


rule data_quoted:
    input:
        summary=rules.prepare_flights.output.summary,
        floor=rules.empirical_floor.output.json,
        wind=rules.wind_convention.output.json,
    output:
        quoted=f"{RESULTS}/data/quoted.csv",
        kinds=f"{RESULTS}/data/flight_kinds.csv",
        qc=f"{RESULTS}/data/qc_flags.csv",
        groups=f"{RESULTS}/data/energy_groups.csv",
    params:
        exclude_flags=config["data"]["floor"]["exclude_flags"],
    log:
        f"{LOGS}/data/data_quoted.log",
    benchmark:
        f"{LOGS}/benchmarks/data_quoted.tsv"
    conda:
        ENV
    script:
        "../scripts/data_quoted.py"


rule data:
    input:
        rules.download.output,
        rules.install_dataset.output,
        rules.prepare_flights.output,
        rules.wind_convention.output,
        rules.empirical_floor.output,
        rules.data_figures.output,
        rules.data_quoted.output,

"""Reusable pieces of the paper-table benchmarks (``benchmarks/table1.py``): metric extraction from eval
results, mean +- std aggregation, the paper's reference figures, the ordering check, the Markdown/JSON
writers, the per-(method, clip) run cache and the motor-trace plot.

Everything here works on plain ``EvalResult.to_dict()`` dictionaries, so it is tested without the sim.
"""

from singingbot.benchmarking.aggregate import extract, summarize_row, va_centroid
from singingbot.benchmarking.cache import file_sha256, load_cached, run_key, save_result
from singingbot.benchmarking.ordering import check_ordering, format_ordering
from singingbot.benchmarking.paper import PAPER_TABLE1, PAPER_TABLE3
from singingbot.benchmarking.tables import markdown_table
from singingbot.io.json_file import write_json

__all__ = [
    "PAPER_TABLE1",
    "PAPER_TABLE3",
    "check_ordering",
    "extract",
    "file_sha256",
    "format_ordering",
    "load_cached",
    "markdown_table",
    "run_key",
    "save_result",
    "summarize_row",
    "va_centroid",
    "write_json",
]

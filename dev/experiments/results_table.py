#!/usr/bin/env python3
"""Prints the rows of results.tsv (written by run_intel.sh) as a markdown table."""
import sys
path = sys.argv[1] if len(sys.argv) > 1 else "/tmp/acc/runs/results.tsv"
print("| run | sim val % | real acc % | corridor | doorway | room | list order | train options |")
print("|---|---|---|---|---|---|---|---|")
for line in open(path):
    p = line.rstrip("\n").split("\t")
    name, val, acc, rc, rd, rr, order, secs, args = p
    args = args.replace("--fov 180 --beams 180 ", "")
    if args.startswith("--maps cold_saarbrucken_seq1 cold_saarbrucken_seq2 cold_saarbrucken_seq3 cold_saarbrucken_seq4 "
                       "cold_stockholm_floor4 cold_stockholm_floor5 cold_stockholm_floor6 cold_stockholm_floor7 "
                       "ipa_vrf_fr101 ipa_vrf_intel ipa_vrf_lab_c_furnitures ipa_vrf_lab_d_furniture "
                       "ipa_vrf_nlb_furniture ipa_vrf_office_e"):
        args = "all 14 maps" + args[len("--maps cold_saarbrucken_seq1 cold_saarbrucken_seq2 cold_saarbrucken_seq3 "
                                        "cold_saarbrucken_seq4 cold_stockholm_floor4 cold_stockholm_floor5 "
                                        "cold_stockholm_floor6 cold_stockholm_floor7 ipa_vrf_fr101 ipa_vrf_intel "
                                        "ipa_vrf_lab_c_furnitures ipa_vrf_lab_d_furniture ipa_vrf_nlb_furniture "
                                        "ipa_vrf_office_e"):]
    args = args.replace("--maps cold_saarbrucken_seq1 cold_saarbrucken_seq2 cold_saarbrucken_seq3 cold_saarbrucken_seq4 "
                        "cold_stockholm_floor4 cold_stockholm_floor5 cold_stockholm_floor6 cold_stockholm_floor7",
                        "--maps cold_*(8)")
    args = args.replace("ipa_vrf_fr101 ipa_vrf_intel ipa_vrf_lab_c_furnitures ipa_vrf_lab_d_furniture "
                        "ipa_vrf_nlb_furniture ipa_vrf_office_e", "ipa_*(6)")
    print(f"| {name} | {val} | {acc} | {rc} | {rd} | {rr} | {order} | `{args.strip()}` |")

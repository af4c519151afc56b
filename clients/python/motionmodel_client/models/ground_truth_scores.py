from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="GroundTruthScores")


@_attrs_define
class GroundTruthScores:
    """Tracks against a user's ground truth: HOTA (mean over IoU 0.05-0.95), and CLEAR MOT and IDF1
    at ``iou_threshold`` (``motionmodel.tracking.metrics``: HOTA as trackeval, the rest as py-motmetrics).

        Attributes:
            file (str):
            rows (int): rows in the file
            rows_scored (int): rows scored: conf != 0, on frames the tracker saw
            frames_scored (int):
            ids (int): ground-truth people scored
            iou_threshold (float):
            hota (float):
            deta (float):
            assa (float):
            detre (float):
            detpr (float):
            assre (float):
            asspr (float):
            loca (float):
            mota (float):
            motp (float): mean 1 - IoU of the matches (lower is better)
            idf1 (float):
            idp (float):
            idr (float):
            precision (float):
            recall (float):
            num_switches (int):
            num_false_positives (int):
            num_misses (int):
            num_matches (int):
            num_objects (int):
            num_predictions (int):
    """

    file: str
    rows: int
    rows_scored: int
    frames_scored: int
    ids: int
    iou_threshold: float
    hota: float
    deta: float
    assa: float
    detre: float
    detpr: float
    assre: float
    asspr: float
    loca: float
    mota: float
    motp: float
    idf1: float
    idp: float
    idr: float
    precision: float
    recall: float
    num_switches: int
    num_false_positives: int
    num_misses: int
    num_matches: int
    num_objects: int
    num_predictions: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        file = self.file

        rows = self.rows

        rows_scored = self.rows_scored

        frames_scored = self.frames_scored

        ids = self.ids

        iou_threshold = self.iou_threshold

        hota = self.hota

        deta = self.deta

        assa = self.assa

        detre = self.detre

        detpr = self.detpr

        assre = self.assre

        asspr = self.asspr

        loca = self.loca

        mota = self.mota

        motp = self.motp

        idf1 = self.idf1

        idp = self.idp

        idr = self.idr

        precision = self.precision

        recall = self.recall

        num_switches = self.num_switches

        num_false_positives = self.num_false_positives

        num_misses = self.num_misses

        num_matches = self.num_matches

        num_objects = self.num_objects

        num_predictions = self.num_predictions

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "file": file,
                "rows": rows,
                "rows_scored": rows_scored,
                "frames_scored": frames_scored,
                "ids": ids,
                "iou_threshold": iou_threshold,
                "hota": hota,
                "deta": deta,
                "assa": assa,
                "detre": detre,
                "detpr": detpr,
                "assre": assre,
                "asspr": asspr,
                "loca": loca,
                "mota": mota,
                "motp": motp,
                "idf1": idf1,
                "idp": idp,
                "idr": idr,
                "precision": precision,
                "recall": recall,
                "num_switches": num_switches,
                "num_false_positives": num_false_positives,
                "num_misses": num_misses,
                "num_matches": num_matches,
                "num_objects": num_objects,
                "num_predictions": num_predictions,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        file = d.pop("file")

        rows = d.pop("rows")

        rows_scored = d.pop("rows_scored")

        frames_scored = d.pop("frames_scored")

        ids = d.pop("ids")

        iou_threshold = d.pop("iou_threshold")

        hota = d.pop("hota")

        deta = d.pop("deta")

        assa = d.pop("assa")

        detre = d.pop("detre")

        detpr = d.pop("detpr")

        assre = d.pop("assre")

        asspr = d.pop("asspr")

        loca = d.pop("loca")

        mota = d.pop("mota")

        motp = d.pop("motp")

        idf1 = d.pop("idf1")

        idp = d.pop("idp")

        idr = d.pop("idr")

        precision = d.pop("precision")

        recall = d.pop("recall")

        num_switches = d.pop("num_switches")

        num_false_positives = d.pop("num_false_positives")

        num_misses = d.pop("num_misses")

        num_matches = d.pop("num_matches")

        num_objects = d.pop("num_objects")

        num_predictions = d.pop("num_predictions")

        ground_truth_scores = cls(
            file=file,
            rows=rows,
            rows_scored=rows_scored,
            frames_scored=frames_scored,
            ids=ids,
            iou_threshold=iou_threshold,
            hota=hota,
            deta=deta,
            assa=assa,
            detre=detre,
            detpr=detpr,
            assre=assre,
            asspr=asspr,
            loca=loca,
            mota=mota,
            motp=motp,
            idf1=idf1,
            idp=idp,
            idr=idr,
            precision=precision,
            recall=recall,
            num_switches=num_switches,
            num_false_positives=num_false_positives,
            num_misses=num_misses,
            num_matches=num_matches,
            num_objects=num_objects,
            num_predictions=num_predictions,
        )

        ground_truth_scores.additional_properties = d
        return ground_truth_scores

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties

from __future__ import annotations

from collections.abc import Mapping
from io import BytesIO
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from .. import types
from ..models.upload_video_body_homography_order import UploadVideoBodyHomographyOrder
from ..types import UNSET, File, FileTypes, Unset

T = TypeVar("T", bound="UploadVideoBody")


@_attrs_define
class UploadVideoBody:
    """
    Attributes:
        file (File): a fixed-camera video (any container OpenCV decodes)
        homography (File | None | Unset): image-to-ground mapping: a 3x3 matrix text file, or a Tsai calibration .xml
        detector (str | Unset): bgsub, knn, hog or combined Default: 'combined'.
        fps (float | None | Unset): frame rate to use instead of the file's
        stride (int | Unset): track every N-th frame Default: 1.
        homography_order (UploadVideoBodyHomographyOrder | Unset): the matrix takes [x, y, 1] or [row, col, 1] (ETH
            H.txt) Default: UploadVideoBodyHomographyOrder.XY.
        image_scale (float | Unset): video size relative to the image the calibration was made for Default: 1.0.
        callback_url (None | str | Unset): POSTed a signed JSON body when the job ends (public http(s))
    """

    file: File
    homography: File | None | Unset = UNSET
    detector: str | Unset = "combined"
    fps: float | None | Unset = UNSET
    stride: int | Unset = 1
    homography_order: UploadVideoBodyHomographyOrder | Unset = UploadVideoBodyHomographyOrder.XY
    image_scale: float | Unset = 1.0
    callback_url: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        file = self.file.to_tuple()

        homography: FileTypes | None | Unset
        if isinstance(self.homography, Unset):
            homography = UNSET
        elif isinstance(self.homography, File):
            homography = self.homography.to_tuple()

        else:
            homography = self.homography

        detector = self.detector

        fps: float | None | Unset
        if isinstance(self.fps, Unset):
            fps = UNSET
        else:
            fps = self.fps

        stride = self.stride

        homography_order: str | Unset = UNSET
        if not isinstance(self.homography_order, Unset):
            homography_order = self.homography_order.value

        image_scale = self.image_scale

        callback_url: None | str | Unset
        if isinstance(self.callback_url, Unset):
            callback_url = UNSET
        else:
            callback_url = self.callback_url

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "file": file,
            }
        )
        if homography is not UNSET:
            field_dict["homography"] = homography
        if detector is not UNSET:
            field_dict["detector"] = detector
        if fps is not UNSET:
            field_dict["fps"] = fps
        if stride is not UNSET:
            field_dict["stride"] = stride
        if homography_order is not UNSET:
            field_dict["homography_order"] = homography_order
        if image_scale is not UNSET:
            field_dict["image_scale"] = image_scale
        if callback_url is not UNSET:
            field_dict["callback_url"] = callback_url

        return field_dict

    def to_multipart(self) -> types.RequestFiles:
        files: types.RequestFiles = []

        files.append(("file", self.file.to_tuple()))

        if not isinstance(self.homography, Unset):
            if isinstance(self.homography, File):
                files.append(("homography", self.homography.to_tuple()))
            else:
                files.append(("homography", (None, str(self.homography).encode(), "text/plain")))

        if not isinstance(self.detector, Unset):
            files.append(("detector", (None, str(self.detector).encode(), "text/plain")))

        if not isinstance(self.fps, Unset):
            if isinstance(self.fps, float):
                files.append(("fps", (None, str(self.fps).encode(), "text/plain")))
            else:
                files.append(("fps", (None, str(self.fps).encode(), "text/plain")))

        if not isinstance(self.stride, Unset):
            files.append(("stride", (None, str(self.stride).encode(), "text/plain")))

        if not isinstance(self.homography_order, Unset):
            files.append(("homography_order", (None, str(self.homography_order.value).encode(), "text/plain")))

        if not isinstance(self.image_scale, Unset):
            files.append(("image_scale", (None, str(self.image_scale).encode(), "text/plain")))

        if not isinstance(self.callback_url, Unset):
            if isinstance(self.callback_url, str):
                files.append(("callback_url", (None, str(self.callback_url).encode(), "text/plain")))
            else:
                files.append(("callback_url", (None, str(self.callback_url).encode(), "text/plain")))

        for prop_name, prop in self.additional_properties.items():
            files.append((prop_name, (None, str(prop).encode(), "text/plain")))

        return files

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        file = File(payload=BytesIO(d.pop("file")))

        def _parse_homography(data: object) -> File | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, bytes):
                    raise TypeError()
                homography_type_0 = File(payload=BytesIO(data))

                return homography_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(File | None | Unset, data)

        homography = _parse_homography(d.pop("homography", UNSET))

        detector = d.pop("detector", UNSET)

        def _parse_fps(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        fps = _parse_fps(d.pop("fps", UNSET))

        stride = d.pop("stride", UNSET)

        _homography_order = d.pop("homography_order", UNSET)
        homography_order: UploadVideoBodyHomographyOrder | Unset
        if isinstance(_homography_order, Unset):
            homography_order = UNSET
        else:
            homography_order = UploadVideoBodyHomographyOrder(_homography_order)

        image_scale = d.pop("image_scale", UNSET)

        def _parse_callback_url(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        callback_url = _parse_callback_url(d.pop("callback_url", UNSET))

        upload_video_body = cls(
            file=file,
            homography=homography,
            detector=detector,
            fps=fps,
            stride=stride,
            homography_order=homography_order,
            image_scale=image_scale,
            callback_url=callback_url,
        )

        upload_video_body.additional_properties = d
        return upload_video_body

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
